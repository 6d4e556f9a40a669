// Sampling of the running simulation into a Recording.
#include "simulation/recorder.hpp"

#include <algorithm>
#include <cmath>

#include "util/vector_clones.hpp"

namespace surge {

static long strideFor(std::optional<double> interval, double dt) {
  if (!interval) return 1;
  return std::max(1L, std::lround(*interval / dt));
}

Recorder::Recorder(const NetworkDefinition& network, const TimeStepPlan& plan) {
  Recording& r = recording_;
  lastStep_ = plan.steps;
  r.sampleStride = strideFor(network.outputs.samplingInterval, plan.dt);
  const std::size_t samples = static_cast<std::size_t>(plan.steps / r.sampleStride + 2);
  r.time.reserve(samples);
  r.nodeHead.resize(network.nodes.size());
  for (auto& series : r.nodeHead) series.reserve(samples);
  r.pipeEnds.resize(network.pipes.size());
  for (auto& ends : r.pipeEnds) {
    for (auto* series : {&ends.flowStart, &ends.flowEnd, &ends.headStart, &ends.headEnd}) series->reserve(samples);
  }
  auto pipeIndex = [&](const std::string& name) {
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      if (network.pipes[p].name == name) return static_cast<int>(p);
    }
    return -1;
  };
  for (const ProbeDefinition& definition : network.outputs.probes) {
    Recording::Probe probe;
    probe.name = definition.name;
    probe.pipe = pipeIndex(definition.pipe);
    const PipeGrid& grid = plan.pipes[probe.pipe];
    probe.point = static_cast<int>(std::lround(definition.position / grid.dx));
    probe.point = std::clamp(probe.point, 0, grid.reaches);
    probe.position = probe.point * grid.dx;
    r.probes.push_back(std::move(probe));
  }
  const long profileStride = network.outputs.profileInterval ? strideFor(network.outputs.profileInterval, plan.dt) : r.sampleStride;
  for (const auto& [name, location] : network.outputs.profilePipes) {
    Recording::Profile profile;
    profile.pipe = pipeIndex(name);
    profile.stride = profileStride;
    const PipeGrid& grid = plan.pipes[profile.pipe];
    for (int i = 0; i <= grid.reaches; ++i) profile.position.push_back(i * grid.dx);
    r.profiles.push_back(std::move(profile));
  }
  for (const auto& [name, location] : network.outputs.envelopePipes) {
    Recording::Envelope envelope;
    envelope.pipe = pipeIndex(name);
    const PipeGrid& grid = plan.pipes[envelope.pipe];
    for (int i = 0; i <= grid.reaches; ++i) envelope.position.push_back(i * grid.dx);
    envelope.headMax.assign(envelope.position.size(), -INFINITY);
    envelope.headMin.assign(envelope.position.size(), INFINITY);
    r.envelopes.push_back(std::move(envelope));
  }
  r.nodeExtremes.assign(network.nodes.size(), {-INFINITY, INFINITY, 0.0, 0.0});
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    if (network.nodes[n].kind != NodeKind::inline_valve) continue;
    const InlineValvePipes sides = network.inlineValvePipes(network.nodes[n]);
    Recording::InlineValve valve;
    valve.node = static_cast<int>(n);
    valve.upstreamPipe = sides.upstreamPipe;
    valve.downstreamPipe = sides.downstreamPipe;
    valve.upstreamEndsAtValve = sides.upstreamEndsAtValve;
    valve.downstreamEndsAtValve = sides.downstreamEndsAtValve;
    valve.headDownstream.reserve(samples);
    valve.flow.reserve(samples);
    valve.downstreamExtremes = {-INFINITY, INFINITY, 0.0, 0.0};
    r.inlineValves.push_back(std::move(valve));
  }
}

namespace {

void updateExtremes(Recording::NodeExtremes& extremes, double head, double time) {
  if (head > extremes.headMax) {
    extremes.headMax = head;
    extremes.timeOfHeadMax = time;
  }
  if (head < extremes.headMin) {
    extremes.headMin = head;
    extremes.timeOfHeadMin = time;
  }
}

// Envelopes are updated at every step (a peak between samples must not be missed), so this loop runs
// as often as the solver's: separate, non-aliasing arrays let it vectorise (util/vector_clones.hpp).
SURGE_HOT_LOOP void updateEnvelope(int points, const double* __restrict heads, double* __restrict highest,
                                   double* __restrict lowest) {
  for (int i = 0; i < points; ++i) {
    highest[i] = heads[i] > highest[i] ? heads[i] : highest[i];
    lowest[i] = heads[i] < lowest[i] ? heads[i] : lowest[i];
  }
}

}  // namespace

void Recorder::record(long step, double time, const std::vector<double>& nodeHead,
                      const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  Recording& r = recording_;
  for (std::size_t n = 0; n < nodeHead.size(); ++n) updateExtremes(r.nodeExtremes[n], nodeHead[n], time);
  for (Recording::InlineValve& valve : r.inlineValves) {
    const PipeSegment& downstream = *segments[valve.downstreamPipe];
    updateExtremes(valve.downstreamExtremes, valve.downstreamEndsAtValve ? downstream.endHead() : downstream.startHead(), time);
  }
  for (Recording::Envelope& envelope : r.envelopes) {
    const std::vector<double>& heads = segments[envelope.pipe]->heads();
    updateEnvelope(static_cast<int>(heads.size()), heads.data(), envelope.headMax.data(), envelope.headMin.data());
  }
  for (Recording::Profile& profile : r.profiles) {
    if (step % profile.stride != 0 && step != lastStep_) continue;
    const PipeSegment& segment = *segments[profile.pipe];
    profile.time.push_back(time);
    profile.head.insert(profile.head.end(), segment.heads().begin(), segment.heads().end());
    profile.flow.insert(profile.flow.end(), segment.flows().begin(), segment.flows().end());
  }
  if (step % r.sampleStride != 0 && step != lastStep_) return;
  r.time.push_back(time);
  for (std::size_t n = 0; n < nodeHead.size(); ++n) r.nodeHead[n].push_back(nodeHead[n]);
  for (std::size_t p = 0; p < segments.size(); ++p) {
    Recording::PipeEnds& ends = r.pipeEnds[p];
    ends.flowStart.push_back(segments[p]->startFlow());
    ends.flowEnd.push_back(segments[p]->endFlow());
    ends.headStart.push_back(segments[p]->startHead());
    ends.headEnd.push_back(segments[p]->endHead());
  }
  for (Recording::InlineValve& valve : r.inlineValves) {
    const PipeSegment& upstream = *segments[valve.upstreamPipe];
    const PipeSegment& downstream = *segments[valve.downstreamPipe];
    valve.headDownstream.push_back(valve.downstreamEndsAtValve ? downstream.endHead() : downstream.startHead());
    valve.flow.push_back(valve.upstreamEndsAtValve ? upstream.endFlow() : -upstream.startFlow());
  }
  for (Recording::Probe& probe : r.probes) {
    probe.head.push_back(segments[probe.pipe]->heads()[probe.point]);
    probe.flow.push_back(segments[probe.pipe]->flows()[probe.point]);
  }
}

}  // namespace surge
