// results.h5: /time, /nodes/<name>/head (+ head_downstream, flow of an inline valve), /pipes/<name>/{flow_start,flow_end,head_start,head_end},
// /probes/<name>/{head,flow}, /pipes/<name>/profile/*, /pipes/<name>/envelope/*; a `units` attribute
// on every dataset; the input YAML and the program version on the root group.
#include <H5Cpp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "surge/results_writer.hpp"

namespace surge {
namespace {

void writeStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

void writeNumberAttribute(H5::H5Object& object, const std::string& name, double value) {
  H5::Attribute attribute = object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void writeSeries(H5::Group& group, const std::string& name, const std::vector<double>& values,
                 const std::string& units, std::size_t columns = 0) {
  const hsize_t rows = columns ? values.size() / columns : values.size();
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(columns)};
  H5::DataSpace space(columns ? 2 : 1, dims);
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  writeStringAttribute(dataset, "units", units);
}

void writeResults(const Simulation& simulation, const std::string& path) {
  const NetworkDefinition& network = simulation.network();
  const Recording& recording = simulation.recording();
  H5::Exception::dontPrint();
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  writeStringAttribute(root, "surge_version", SURGE_VERSION);
  writeStringAttribute(root, "network_name", network.name);
  writeStringAttribute(root, "network_file", network.sourceFile);
  writeStringAttribute(root, "network_yaml", network.sourceText);
  writeNumberAttribute(root, "time_step", simulation.plan().dt);
  writeStringAttribute(root, "units_note", "SI units throughout; each dataset has a `units` attribute");
  writeSeries(root, "time", recording.time, "s");

  H5::Group nodes = file.createGroup("/nodes");
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    H5::Group group = nodes.createGroup(network.nodes[n].name);
    writeStringAttribute(group, "type", nodeKindName(network.nodes[n].kind));
    writeSeries(group, "head", recording.nodeHead[n], "m");
  }
  // An inline valve's `head` is its upstream side; the downstream side and the flow through it.
  for (const Recording::InlineValve& valve : recording.inlineValves) {
    H5::Group group = nodes.openGroup(network.nodes[valve.node].name);
    writeStringAttribute(group, "head_side", "upstream (pipe '" + network.pipes[valve.upstreamPipe].name + "')");
    writeSeries(group, "head_downstream", valve.headDownstream, "m");
    writeSeries(group, "flow", valve.flow, "m^3/s");
  }
  H5::Group pipes = file.createGroup("/pipes");
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    const PipeDefinition& pipe = network.pipes[p];
    H5::Group group = pipes.createGroup(pipe.name);
    writeStringAttribute(group, "start_node", pipe.startNode);
    writeStringAttribute(group, "end_node", pipe.endNode);
    writeStringAttribute(group, "solver", solverName(network.solverOf(pipe)));
    writeStringAttribute(group, "friction", frictionName(network.frictionOf(pipe).model));
    const Recording::PipeEnds& ends = recording.pipeEnds[p];
    writeSeries(group, "flow_start", ends.flowStart, "m^3/s");
    writeSeries(group, "flow_end", ends.flowEnd, "m^3/s");
    writeSeries(group, "head_start", ends.headStart, "m");
    writeSeries(group, "head_end", ends.headEnd, "m");
  }
  for (const Recording::Profile& profile : recording.profiles) {
    H5::Group group = file.createGroup("/pipes/" + network.pipes[profile.pipe].name + "/profile");
    writeSeries(group, "x", profile.position, "m");
    writeSeries(group, "time", profile.time, "s");
    writeSeries(group, "head", profile.head, "m", profile.position.size());
    writeSeries(group, "flow", profile.flow, "m^3/s", profile.position.size());
  }
  for (const Recording::Envelope& envelope : recording.envelopes) {
    H5::Group group = file.createGroup("/pipes/" + network.pipes[envelope.pipe].name + "/envelope");
    writeSeries(group, "x", envelope.position, "m");
    writeSeries(group, "head_max", envelope.headMax, "m");
    writeSeries(group, "head_min", envelope.headMin, "m");
  }
  if (!recording.probes.empty()) {
    H5::Group probes = file.createGroup("/probes");
    for (const Recording::Probe& probe : recording.probes) {
      H5::Group group = probes.createGroup(probe.name);
      writeStringAttribute(group, "pipe", network.pipes[probe.pipe].name);
      writeNumberAttribute(group, "x", probe.position);
      writeSeries(group, "head", probe.head, "m");
      writeSeries(group, "flow", probe.flow, "m^3/s");
    }
  }
  file.close();
}

}  // namespace

void writeRunOutputs(const Simulation& simulation, const std::string& directory) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const fs::path results = fs::path(directory) / "results.h5";
  const fs::path summary = fs::path(directory) / "summary.json";
  const fs::path resultsTemporary = fs::path(directory) / ".results.h5.partial";
  const fs::path summaryTemporary = fs::path(directory) / ".summary.json.partial";
  try {
    writeResults(simulation, resultsTemporary.string());
    std::ofstream out(summaryTemporary);
    out << summaryJson(simulation) << '\n';
    out.close();
    if (!out) throw std::runtime_error("cannot write " + summaryTemporary.string());
    fs::rename(resultsTemporary, results);
    fs::rename(summaryTemporary, summary);
  } catch (const H5::Exception& error) {
    std::error_code ignored;
    fs::remove(resultsTemporary, ignored);
    fs::remove(summaryTemporary, ignored);
    throw std::runtime_error("cannot write " + results.string() + ": " + error.getDetailMsg());
  } catch (...) {
    std::error_code ignored;
    fs::remove(resultsTemporary, ignored);
    fs::remove(summaryTemporary, ignored);
    throw;
  }
}

}  // namespace surge
