// Sampling of the running simulation into fixed-size blocks, handed to a RecordingSink.
#include "simulation/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>

#include "segment/envelope.hpp"
#include "util/cache_aligned_array.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace surge {

static long strideFor(std::optional<double> interval, double dt) {
  if (!interval) return 1;
  return std::max(1L, std::lround(*interval / dt));
}

// Rows per block: enough that one block of one dataset is about kTargetDatasetBlockBytes (a few
// large HDF5 writes per run instead of one per step), at most kMaxRowsPerBlock, and small enough
// that all buffers of one kind together stay within kBufferBudgetBytes on a large network.
constexpr std::size_t kMaxRowsPerBlock = 1024;
constexpr std::size_t kTargetDatasetBlockBytes = std::size_t{1} << 20;
// 256 MiB: every block costs one write per dataset (about 30 µs each in HDF5 however few its rows),
// and a large network has one dataset per node and pipe end (46 000 for 10 226 pipes), so a budget
// that splits its run into many short blocks costs seconds (measured: 32 MiB, 91-row blocks, took
// the 10 s run of that network's stepping loop from 0.6 s to 5.4 s); 256 MiB writes it in one block.
constexpr std::size_t kBufferBudgetBytes = std::size_t{256} << 20;
// The sample blocks' share of it is split between the two storages of a streamed run.
constexpr std::size_t kSampleStorages = 2;

#if defined(__SSE2__)
constexpr bool kStreamsColumns = true;
#else
constexpr bool kStreamsColumns = false;  // no portable non-temporal store: ordinary stores
#endif

// The first element of `storage` on a 64-byte boundary (storage has kDoublesPerCacheLine spare doubles).
static double* firstLineOf(std::vector<double>& storage) {
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  const std::uintptr_t line = kCacheLineBytes;
  return storage.data() + ((line - address % line) % line) / sizeof(double);
}

static std::size_t rowsPerBlock(std::size_t bytesPerRowOfOneDataset, std::size_t bytesPerRowOfAll, std::size_t plannedRows) {
  const std::size_t rows = std::min({kTargetDatasetBlockBytes / bytesPerRowOfOneDataset, kBufferBudgetBytes / bytesPerRowOfAll,
                                     plannedRows, kMaxRowsPerBlock});
  return std::max<std::size_t>(rows, 1);
}

// Rows of a series sampled every `stride` steps over `steps` steps: steps 0, k, 2k, ... and the last.
static std::size_t plannedRowsOf(long steps, long stride) {
  return static_cast<std::size_t>(steps / stride + 1 + (steps % stride != 0 ? 1 : 0));
}

std::vector<std::size_t> sampleSeriesSources(const NetworkDefinition& network, const Recording& r) {
  const std::size_t nodes = network.nodes.size(), pipes = network.pipes.size();
  const std::size_t firstPipe = 1 + nodes;
  std::unordered_map<std::string, std::size_t> nodeSeries;
  for (std::size_t n = 0; n < nodes; ++n) nodeSeries.emplace(network.nodes[n].name, 1 + n);
  std::vector<std::size_t> sources(SampleBlock::seriesCount(nodes, pipes, r.probes.size(), r.inlineValves.size()));
  for (std::size_t s = 0; s < sources.size(); ++s) sources[s] = s;
  for (std::size_t p = 0; p < pipes; ++p) {
    std::size_t* pipe = sources.data() + firstPipe + 4 * p;
    pipe[SampleBlock::headStart] = nodeSeries.at(network.pipes[p].startNode);
    pipe[SampleBlock::headEnd] = nodeSeries.at(network.pipes[p].endNode);
  }
  const std::size_t firstValve = firstPipe + 4 * pipes + 2 * r.probes.size();
  for (std::size_t k = 0; k < r.inlineValves.size(); ++k) {
    const Recording::InlineValve& valve = r.inlineValves[k];
    const std::size_t pipe = firstPipe + 4 * static_cast<std::size_t>(valve.downstreamPipe);
    sources[pipe + (valve.downstreamEndsAtValve ? SampleBlock::headEnd : SampleBlock::headStart)] =
        firstValve + 2 * k + SampleBlock::valveHeadDownstream;
  }
  return sources;
}

// The column of each sample series (Recorder::columnOfSeries_): the series that are their own
// source (sampleSeriesSources) get a column each, in series order: the time, the node heads, each
// pipe's flowStart and flowEnd, the probes and the inline valves; the others, the column of their source.
static std::vector<std::size_t> sampleColumns(const NetworkDefinition& network, const Recording& r) {
  const std::vector<std::size_t> sources = sampleSeriesSources(network, r);
  std::vector<std::size_t> columns(sources.size());
  std::size_t next = 0;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    if (sources[s] == s) columns[s] = next++;
  }
  // A source precedes every series that shares it, except the inline valves' own downstream-head
  // series, which come after the pipes: a second pass gives those pipe ends their columns.
  for (std::size_t s = 0; s < sources.size(); ++s) {
    if (sources[s] != s) columns[s] = columns[sources[s]];
  }
  return columns;
}

// The sample columns a recorder of `layout` stores (Recorder::columnOfSeries_): the time, the node
// heads, each pipe's two end flows (its end heads are its nodes' columns), and two per probe and per
// inline valve.
static std::size_t storedColumnsOf(const Recording& layout) {
  return 1 + layout.nodeHead.size() + 2 * layout.pipeEnds.size() + 2 * layout.probes.size() + 2 * layout.inlineValves.size();
}

// Doubles from one column of a block to the next: its rows rounded up to whole staged groups, so
// that each group of a column is whole 64-byte lines (Recorder::columnStride_).
static std::size_t columnStrideFor(std::size_t rowsPerBlock) {
  constexpr std::size_t group = Recorder::stagedRowsPerGroup();
  return (rowsPerBlock + group - 1) / group * group;
}

Recording recordingLayout(const NetworkDefinition& network, const TimeStepPlan& plan) {
  Recording r;
  r.sampleStride = strideFor(network.outputs.samplingInterval, plan.dt);
  r.nodeHead.resize(network.nodes.size());
  r.pipeEnds.resize(network.pipes.size());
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
  std::vector<int> profiled;
  if (network.outputs.profileEveryPipe) {
    for (std::size_t p = 0; p < network.pipes.size(); ++p) profiled.push_back(static_cast<int>(p));
  }
  for (const auto& [name, location] : network.outputs.profilePipes) profiled.push_back(pipeIndex(name));
  for (const int pipe : profiled) {
    Recording::Profile profile;
    profile.pipe = pipe;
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
    valve.downstreamExtremes = {-INFINITY, INFINITY, 0.0, 0.0};
    r.inlineValves.push_back(std::move(valve));
  }
  r.plannedSamples = plannedRowsOf(plan.steps, r.sampleStride);
  // Rows per block from the columns stored, so that the two storages a run streaming to a thread of
  // its own alternates between (RecordingSink::takeSamples) stay within the budget together.
  r.sampleRowsPerBlock = rowsPerBlock(sizeof(double), kSampleStorages * storedColumnsOf(r) * sizeof(double), r.plannedSamples);
  std::size_t widestProfile = 0, profilePoints = 0;
  for (const Recording::Profile& profile : r.profiles) {
    widestProfile = std::max(widestProfile, profile.position.size());
    profilePoints += profile.position.size();
  }
  if (!r.profiles.empty()) {
    // Per row: head and flow at every point, and the time, of every profile.
    r.plannedProfileRows = plannedRowsOf(plan.steps, profileStride);
    r.profileRowsPerBlock = rowsPerBlock(widestProfile * sizeof(double), (2 * profilePoints + r.profiles.size()) * sizeof(double),
                                         r.plannedProfileRows);
  }
  return r;
}

bool Recorder::streamsColumnsOf(const Recording& layout) {
  return storedColumnsOf(layout) * columnStrideFor(layout.sampleRowsPerBlock) * sizeof(double) >= kSmallestStreamedBlockBytes;
}

Recorder::Recorder(const NetworkDefinition& network, const TimeStepPlan& plan) : recording_(recordingLayout(network, plan)) {
  const Recording& r = recording_;
  lastStep_ = plan.steps;
  columnCount_ = storedColumnsOf(r);
  columnOfSeries_ = std::make_shared<const std::vector<std::size_t>>(sampleColumns(network, r));
  columnStride_ = columnStrideFor(r.sampleRowsPerBlock);
  useSampleStorage(newSampleStorage());
  streamsColumns_ = kStreamsColumns && streamsColumnsOf(r);
  stage_.assign(kStagedRows * columnCount_, 0.0);
  // Pipe → its profiles and envelopes, each pipe's in their listed order.
  auto indexByPipe = [&](const auto& items, std::vector<int>& start, std::vector<int>& order) {
    start.assign(network.pipes.size() + 1, 0);
    for (const auto& item : items) ++start[item.pipe + 1];
    for (std::size_t p = 0; p < network.pipes.size(); ++p) start[p + 1] += start[p];
    order.assign(items.size(), 0);
    std::vector<int> next(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < items.size(); ++k) order[next[items[k].pipe]++] = static_cast<int>(k);
  };
  indexByPipe(r.profiles, profileStart_, profileOfPipe_);
  indexByPipe(r.envelopes, envelopeStart_, envelopeOfPipe_);
  std::size_t envelopeDoubles = 0;
  for (const Recording::Envelope& envelope : r.envelopes) {
    // Room for the shift attachEnvelopes gives an envelope that its segment tracks.
    const std::size_t padded = roundUpToCacheLines(envelope.position.size() + kTrackedEnvelopeShift);
    envelopeOffset_.push_back(envelopeDoubles);
    envelopePadded_.push_back(padded);
    envelopeDoubles += 2 * padded;
  }
  envelopeStorage_.assign(envelopeDoubles + kDoublesPerCacheLine, 0.0);  // room to start on a line boundary
  envelopeInSegment_.assign(r.envelopes.size(), 0);
  for (std::size_t k = 0; k < r.envelopes.size(); ++k) {
    double* highest = envelopeBase() + envelopeOffset_[k];
    std::fill(highest, highest + envelopePadded_[k], -INFINITY);
    std::fill(highest + envelopePadded_[k], highest + 2 * envelopePadded_[k], INFINITY);
  }
  for (const Recording::Profile& profile : r.profiles) {
    ProfileBuffer buffer;
    buffer.time.assign(r.profileRowsPerBlock, 0.0);
    buffer.head.assign(r.profileRowsPerBlock * profile.position.size(), 0.0);
    buffer.flow.assign(r.profileRowsPerBlock * profile.position.size(), 0.0);
    profileBuffers_.push_back(std::move(buffer));
  }
}

namespace {

// The time series of a Recording in SampleBlock's order (recording_sink.hpp); const or not, as the
// recording is.
template <class RecordingType>
auto seriesInBlockOrder(RecordingType& recording) {
  using Series = std::conditional_t<std::is_const_v<RecordingType>, const std::vector<double>, std::vector<double>>;
  std::vector<Series*> series{&recording.time};
  for (auto& head : recording.nodeHead) series.push_back(&head);
  for (auto& ends : recording.pipeEnds) {
    for (Series* values : {&ends.flowStart, &ends.flowEnd, &ends.headStart, &ends.headEnd}) series.push_back(values);
  }
  for (auto& probe : recording.probes) {
    series.push_back(&probe.head);
    series.push_back(&probe.flow);
  }
  for (auto& valve : recording.inlineValves) {
    series.push_back(&valve.headDownstream);
    series.push_back(&valve.flow);
  }
  return series;
}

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

// An inline valve's downstream-side head and its flow (upstream → downstream), from its two pipes.
double downstreamHeadOf(const Recording::InlineValve& valve, const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  const PipeSegment& downstream = *segments[valve.downstreamPipe];
  return valve.downstreamEndsAtValve ? downstream.endHead() : downstream.startHead();
}
double flowOf(const Recording::InlineValve& valve, const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  const PipeSegment& upstream = *segments[valve.upstreamPipe];
  return valve.upstreamEndsAtValve ? upstream.endFlow() : -upstream.startFlow();
}

}  // namespace

void streamStagedGroup(const double* stage, std::size_t columnCount, std::size_t begin, std::size_t end,
                       double* firstRowOfColumns, std::size_t stride) {
  constexpr std::size_t rows = Recorder::stagedRowsPerGroup();
  static_assert(rows % 8 == 0, "a group of a series is whole 64-byte lines");
  for (std::size_t s = begin; s < end; ++s) {
    const double* staged = stage + s;
    double* line = firstRowOfColumns + s * stride;
#if defined(__SSE2__)
    for (std::size_t row = 0; row < rows; row += 2) {
      _mm_stream_pd(line + row, _mm_set_pd(staged[(row + 1) * columnCount], staged[row * columnCount]));
    }
#else
    for (std::size_t row = 0; row < rows; ++row) line[row] = staged[row * columnCount];
#endif
  }
}

namespace {

// Orders this thread's non-temporal stores before its later stores (the barrier, the flush).
void fenceStreamedRows() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace

void Recorder::record(long step, double time, const std::vector<double>& nodeHead,
                      const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  prepare(step);
  recordNodes(step, time, nodeHead, 0, static_cast<int>(nodeHead.size()));
  recordPipes(step, time, segments, 0, static_cast<int>(segments.size()));
  recordPipeEndsOf(step, segments, 0, static_cast<int>(segments.size()));
  finishStep(step, time, segments);
}

void Recorder::prepare(long step) {
  // A full block is handed on when the next row needs its space, so the last block, full or not,
  // goes by recording() or flush() after the run: a run's stepping time (wall_seconds) does not
  // include writing it, and a run that fits one block (most do) writes its file after the stepping.
  if (step != preparedStep_) preparedStep_ = step, preparedSamples_ = samplesAt(step), preparedProfiles_ = profilesAt(step);
  if (preparedProfiles_ && profileRows_ == recording_.profileRowsPerBlock) flushProfiles();
  if (preparedSamples_ && sampleRows_ == recording_.sampleRowsPerBlock) flushSamples();
}

void Recorder::recordNodes(long step, double time, const std::vector<double>& nodeHead, int begin, int end) {
  Recording& r = recording_;
  for (int n = begin; n < end; ++n) updateExtremes(r.nodeExtremes[n], nodeHead[n], time);
  if (!samplesNow(step)) return;
  double* row = stagedRow() + 1;  // series 1 + n: node n
  for (int n = begin; n < end; ++n) row[n] = nodeHead[n];
  if (completesStagedRows()) {
    moveStagedRows(1 + begin, 1 + end);
    // This thread's pipes were moved in its recordPipes before recordNodes in the stepping (the
    // contract in recorder.hpp); in record(), at step 0, finishStep fences them.
    if (streamsColumns_) fenceStreamedRows();
  }
}

void Recorder::recordPipes(long step, double time, const std::vector<std::unique_ptr<PipeSegment>>& segments, int begin,
                           int end) {
  Recording& r = recording_;
  for (int k = envelopeStart_[begin]; k < envelopeStart_[end]; ++k) {
    const int envelope = envelopeOfPipe_[k];
    if (envelopeInSegment_[envelope]) continue;
    const std::span<const double> heads = segments[r.envelopes[envelope].pipe]->heads();
    double* highest = envelopeBase() + envelopeOffset_[envelope];
    updateEnvelope(static_cast<int>(heads.size()), heads.data(), highest, highest + envelopePadded_[envelope]);
  }
  if (profilesNow(step)) {
    for (int k = profileStart_[begin]; k < profileStart_[end]; ++k) {
      const int profile = profileOfPipe_[k];
      const PipeSegment& segment = *segments[r.profiles[profile].pipe];
      ProfileBuffer& buffer = profileBuffers_[profile];
      const std::size_t points = segment.heads().size();
      buffer.time[profileRows_] = time;
      std::memcpy(buffer.head.data() + profileRows_ * points, segment.heads().data(), points * sizeof(double));
      std::memcpy(buffer.flow.data() + profileRows_ * points, segment.flows().data(), points * sizeof(double));
    }
  }
}

void Recorder::recordPipeEnds(long step, const EndState* endStates, int begin, int end) {
  // The end flows, from the node solves that set them (each segment's end flows are −inflow at its
  // start and inflow at its end, as it stores them); the end heads are the nodes' (columnOfSeries_).
  // One contiguous pass over the solves' results: reading them from 10 000 segments was a virtual
  // call and two scattered loads per pipe.
  writePipeEnds(step, begin, end, [endStates](int p, double* ends) {
    ends[0] = -endStates[2 * p].inflow;
    ends[1] = endStates[2 * p + 1].inflow;
  });
}

void Recorder::recordPipeEndsOf(long step, const std::vector<std::unique_ptr<PipeSegment>>& segments, int begin, int end) {
  writePipeEnds(step, begin, end, [&segments](int p, double* ends) {
    const std::span<const double> flows = segments[p]->flows();  // one virtual call, not two
    ends[0] = flows.front();
    ends[1] = flows.back();
  });
}

template <class EndFlows>
void Recorder::writePipeEnds(long step, int begin, int end, EndFlows&& endFlows) {
  if (!samplesNow(step)) return;
  const std::size_t first = firstPipeColumn() + 2 * static_cast<std::size_t>(begin);  // pipe `begin`'s first column
  double* row = stagedRow() + first;
  for (int p = begin; p < end; ++p, row += 2) endFlows(p, row);
  if (completesStagedRows()) moveStagedRows(first, first + 2 * static_cast<std::size_t>(end - begin));
}

void Recorder::finishStep(long step, double time, const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  Recording& r = recording_;
  for (Recording::InlineValve& valve : r.inlineValves) {
    updateExtremes(valve.downstreamExtremes, downstreamHeadOf(valve, segments), time);
  }
  finished_ = finished_ || step == lastStep_;
  if (profilesNow(step)) ++profileRows_;
  if (!samplesNow(step)) return;
  double* staged = stagedRow();
  staged[0] = time;
  const std::size_t first = firstProbeColumn();
  double* row = staged + first;
  for (const Recording::Probe& probe : r.probes) {
    row[SampleBlock::probeHead] = segments[probe.pipe]->heads()[probe.point];
    row[SampleBlock::probeFlow] = segments[probe.pipe]->flows()[probe.point];
    row += 2;
  }
  for (const Recording::InlineValve& valve : r.inlineValves) {
    row[SampleBlock::valveHeadDownstream] = downstreamHeadOf(valve, segments);
    row[SampleBlock::valveFlow] = flowOf(valve, segments);
    row += 2;
  }
  if (completesStagedRows()) {
    moveStagedRows(0, 1);
    moveStagedRows(first, columnCount_);
    if (streamsColumns_) fenceStreamedRows();
    stagedFrom_ = sampleRows_ + 1;
  }
  ++sampleRows_;
}

void Recorder::moveStagedRows(std::size_t begin, std::size_t end) {
  const std::size_t groupStart = sampleRows_ - sampleRows_ % kStagedRows;
  moveStagedRows(begin, end, std::max(groupStart, stagedFrom_), sampleRows_ + 1);
}

void Recorder::moveStagedRows(std::size_t begin, std::size_t end, std::size_t firstRow, std::size_t endRow) {
  if (streamsColumns_ && firstRow % kStagedRows == 0 && endRow == firstRow + kStagedRows) {
    streamStagedGroup(stage_.data(), columnCount_, begin, end, samples_ + firstRow, columnStride_);
    return;
  }
  for (std::size_t s = begin; s < end; ++s) {
    double* column = samples_ + s * columnStride_;
    for (std::size_t row = firstRow; row < endRow; ++row) column[row] = stage_[(row % kStagedRows) * columnCount_ + s];
  }
}

void Recorder::moveUnfinishedStagedRows() {
  // The rows of a group that a flush or the end of a block cut short.
  if (stagedFrom_ < sampleRows_) moveStagedRows(0, columnCount_, stagedFrom_, sampleRows_);
  stagedFrom_ = sampleRows_;
}

std::shared_ptr<SampleStorage> Recorder::newSampleStorage() {
  auto storage = std::make_shared<SampleStorage>();
  storage->values.assign(columnCount_ * columnStride_ + kDoublesPerCacheLine, 0.0);  // room to start on a line boundary
  storage->columns = columnOfSeries_;
  ++sampleStoragesMade_;
  return storage;
}

void Recorder::useSampleStorage(std::shared_ptr<SampleStorage> storage) {
  sampleStorage_ = std::move(storage);
  samples_ = firstLineOf(sampleStorage_->values);
}

void Recorder::flushSamples() {
  if (sampleRows_ == 0) return;
  moveUnfinishedStagedRows();
  const Recording& r = recording_;
  // The storage stays this recorder's too until the next one is in hand: if the sink throws, the
  // rows are where they were.
  std::shared_ptr<SampleStorage> next =
      sink_->takeSamples({sampleRows_, columnStride_, r.nodeHead.size(), r.pipeEnds.size(), r.probes.size(),
                          r.inlineValves.size(), samples_, columnOfSeries_->data()},
                         sampleStorage_);
  // After the last step nothing more is recorded: no storage is made for rows that never come (the
  // one handed on stays the current one, never written again).
  if (!next && finished_) next = sampleStorage_;
  if (!next) next = spareSampleStorage_ ? std::move(spareSampleStorage_) : newSampleStorage();
  useSampleStorage(std::move(next));
  sampleRows_ = 0;
  stagedFrom_ = 0;
  handedOn_ = true;
}

void Recorder::flushProfiles() {
  if (profileRows_ == 0) return;
  for (std::size_t k = 0; k < profileBuffers_.size(); ++k) {
    const ProfileBuffer& buffer = profileBuffers_[k];
    sink_->appendProfile({k, profileRows_, recording_.profiles[k].position.size(), buffer.time.data(), buffer.head.data(),
                          buffer.flow.data()});
  }
  profileRows_ = 0;
  handedOn_ = true;
}

void Recorder::flush() {
  flushSamples();
  flushProfiles();
}

void Recorder::streamTo(RecordingSink& sink) {
  if (sink_ != &memory_) throw std::logic_error("Recorder::streamTo: the recording already streams to a sink");
  // The spare first: if its memory cannot be had, the recorder is as it was, still recording to memory.
  if (sink.keepsSampleBlocks() && recording_.plannedSamples > recording_.sampleRowsPerBlock && !spareSampleStorage_) {
    spareSampleStorage_ = newSampleStorage();
  }
  if (handedOn_) takeBackFromMemory();
  sink_ = &sink;
}

// Rows already handed to memory (recording() was read before streaming began, e.g. for the file's
// layout) move back into the buffers ahead of the rows still there, so the new sink gets every row.
void Recorder::takeBackFromMemory() {
  moveUnfinishedStagedRows();
  Recording& r = recording_;
  const std::size_t samples = r.time.size(), capacity = r.sampleRowsPerBlock, stride = columnStride_;
  std::size_t profileRows = r.profiles.empty() ? 0 : r.profiles.front().time.size();
  if (samples + sampleRows_ > capacity || profileRows + profileRows_ > r.profileRowsPerBlock) {
    throw std::logic_error("Recorder::streamTo: more rows were recorded than one block holds");
  }
  // Each column once: the series that share one (a pipe end's head and its node's) hold the same
  // values in memory, since memory got them from that column.
  const std::vector<std::vector<double>*> series = seriesInBlockOrder(r);
  std::vector<char> columnDone(columnCount_, 0);
  for (std::size_t s = 0; s < series.size(); ++s) {
    const std::size_t c = (*columnOfSeries_)[s];
    if (!columnDone[c]) {
      columnDone[c] = 1;
      double* column = samples_ + c * stride;
      std::copy_backward(column, column + sampleRows_, column + samples + sampleRows_);
      std::copy(series[s]->begin(), series[s]->end(), column);
    }
    series[s]->clear();
  }
  sampleRows_ += samples;
  stagedFrom_ = sampleRows_;  // the rows taken back are in the columns already
  for (std::size_t k = 0; k < r.profiles.size(); ++k) {
    Recording::Profile& profile = r.profiles[k];
    ProfileBuffer& buffer = profileBuffers_[k];
    const std::size_t points = profile.position.size();
    std::copy_backward(buffer.time.begin(), buffer.time.begin() + profileRows_, buffer.time.begin() + profileRows + profileRows_);
    std::copy(profile.time.begin(), profile.time.end(), buffer.time.begin());
    for (auto [memory, buffered] : {std::pair{&profile.head, &buffer.head}, std::pair{&profile.flow, &buffer.flow}}) {
      std::copy_backward(buffered->begin(), buffered->begin() + profileRows_ * points, buffered->begin() + (profileRows + profileRows_) * points);
      std::copy(memory->begin(), memory->end(), buffered->begin());
      memory->clear();
    }
    profile.time.clear();
  }
  profileRows_ += profileRows;
  handedOn_ = false;
}

const Recording& Recorder::recording() {
  // A streaming sink gets the rows by blocks during the run and the last one once the run is over
  // (before that, reading the layout must not hand it rows: the file may not exist yet).
  if (sink_ == &memory_ || finished_) flush();
  copyEnvelopesToRecording();
  return recording_;
}

void Recorder::attachEnvelopes(const std::vector<std::unique_ptr<PipeSegment>>& segments) {
  if (envelopesAttached_) return;  // a second pass would move the tracked extremes again
  envelopesAttached_ = true;
  std::vector<char> pipeTracked(segments.size(), 0);
  for (std::size_t k = 0; k < recording_.envelopes.size(); ++k) {
    const int pipe = recording_.envelopes[k].pipe;
    if (pipeTracked[pipe]) continue;  // a pipe listed twice: its segment keeps the first only
    // A segment folds its points into the extremes with vector stores from some point on (MOC from
    // point 1, SPH from 2): it gets them shifted by up to kTrackedEnvelopeShift doubles into the
    // region, so that this point starts a cache line and those stores take one line each instead of
    // straddling two (the MOC envelope kernel at the rig's 761 reaches 0.55 → 0.52 ns;
    // docs/performance.md §Kernels).
    const auto start = static_cast<std::size_t>(segments[pipe]->envelopeVectorStart());
    const std::size_t shift = (kDoublesPerCacheLine - start % kDoublesPerCacheLine) % kDoublesPerCacheLine;
    double* highest = envelopeBase() + envelopeOffset_[k];
    double* lowest = highest + envelopePadded_[k];
    if (!segments[pipe]->trackEnvelope(highest + shift, lowest + shift)) continue;
    // It reads them from its next step on: move step 0's extremes there first.
    if (shift != 0) {
      const std::size_t points = recording_.envelopes[k].position.size();
      std::copy_backward(highest, highest + points, highest + shift + points);
      std::copy_backward(lowest, lowest + points, lowest + shift + points);
      envelopeOffset_[k] += shift;
    }
    envelopeInSegment_[k] = pipeTracked[pipe] = 1;
  }
}

double* Recorder::envelopeBase() { return firstLineOf(envelopeStorage_); }

void Recorder::copyEnvelopesToRecording() {
  for (std::size_t k = 0; k < recording_.envelopes.size(); ++k) {
    Recording::Envelope& envelope = recording_.envelopes[k];
    const double* highest = envelopeBase() + envelopeOffset_[k];
    std::copy(highest, highest + envelope.headMax.size(), envelope.headMax.begin());
    std::copy(highest + envelopePadded_[k], highest + envelopePadded_[k] + envelope.headMin.size(), envelope.headMin.begin());
  }
}

std::size_t Recorder::bufferedBytes() const {
  // Every sample storage made, wherever it is now (the sink may hold one).
  std::size_t doubles = sampleStoragesMade_ * sampleStorage_->values.capacity() + stage_.capacity();
  for (const ProfileBuffer& buffer : profileBuffers_) doubles += buffer.time.capacity() + buffer.head.capacity() + buffer.flow.capacity();
  return doubles * sizeof(double);
}

void MemoryRecordingSink::appendSamples(const SampleBlock& block) {
  Recording& r = recording_;
  auto append = [&](std::vector<double>& series, const double* values) { series.insert(series.end(), values, values + block.rows); };
  append(r.time, block.time());
  for (std::size_t n = 0; n < block.nodes; ++n) append(r.nodeHead[n], block.nodeHead(n));
  for (std::size_t p = 0; p < block.pipes; ++p) {
    Recording::PipeEnds& ends = r.pipeEnds[p];
    append(ends.flowStart, block.pipeEnd(p, SampleBlock::flowStart));
    append(ends.flowEnd, block.pipeEnd(p, SampleBlock::flowEnd));
    append(ends.headStart, block.pipeEnd(p, SampleBlock::headStart));
    append(ends.headEnd, block.pipeEnd(p, SampleBlock::headEnd));
  }
  for (std::size_t k = 0; k < block.probes; ++k) {
    append(r.probes[k].head, block.probe(k, SampleBlock::probeHead));
    append(r.probes[k].flow, block.probe(k, SampleBlock::probeFlow));
  }
  for (std::size_t k = 0; k < block.inlineValves; ++k) {
    append(r.inlineValves[k].headDownstream, block.inlineValve(k, SampleBlock::valveHeadDownstream));
    append(r.inlineValves[k].flow, block.inlineValve(k, SampleBlock::valveFlow));
  }
}

void MemoryRecordingSink::appendProfile(const ProfileBlock& block) {
  Recording::Profile& profile = recording_.profiles[block.profile];
  const std::size_t values = block.rows * block.points;
  profile.time.insert(profile.time.end(), block.time, block.time + block.rows);
  profile.head.insert(profile.head.end(), block.head, block.head + values);
  profile.flow.insert(profile.flow.end(), block.flow, block.flow + values);
}

void replayRecording(const Recording& recording, RecordingSink& sink) {
  const std::size_t nodes = recording.nodeHead.size(), pipes = recording.pipeEnds.size(), probes = recording.probes.size(),
                    inlineValves = recording.inlineValves.size();
  const std::size_t capacity = recording.sampleRowsPerBlock;
  const std::vector<const std::vector<double>*> series = seriesInBlockOrder(recording);
  std::vector<double> block(series.size() * capacity);
  for (std::size_t first = 0; first < recording.time.size(); first += capacity) {
    const std::size_t rows = std::min(capacity, recording.time.size() - first);
    for (std::size_t s = 0; s < series.size(); ++s) std::copy_n(series[s]->data() + first, rows, block.data() + s * capacity);
    sink.appendSamples({rows, capacity, nodes, pipes, probes, inlineValves, block.data()});
  }
  for (std::size_t k = 0; k < recording.profiles.size(); ++k) {
    const Recording::Profile& profile = recording.profiles[k];
    const std::size_t points = profile.position.size();
    for (std::size_t first = 0; first < profile.time.size(); first += recording.profileRowsPerBlock) {
      const std::size_t rows = std::min(recording.profileRowsPerBlock, profile.time.size() - first);
      sink.appendProfile({k, rows, points, profile.time.data() + first, profile.head.data() + first * points,
                          profile.flow.data() + first * points});
    }
  }
}

}  // namespace surge
