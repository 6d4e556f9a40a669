// results.h5: /time, /nodes/<name>/head (+ head_downstream, flow of an inline valve), /pipes/<name>/{flow_start,flow_end,head_start,head_end},
// /probes/<name>/{head,flow}, /pipes/<name>/profile/*, /pipes/<name>/envelope/*; a `units` attribute
// on every dataset; the input YAML and the program version on the root group. Time series are
// created at their planned size, each recorder block written into its place as one hyperslab.
#include "io/results_file.hpp"

#include <H5Cpp.h>

#include <vector>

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

// A dataset known whole when it is written (grid positions, envelopes).
void writeFixedSeries(H5::Group& group, const std::string& name, const std::vector<double>& values, const std::string& units) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  writeStringAttribute(dataset, "units", units);
}

// A time series of scalars (columns = 0) or of rows of `columns` values, written block by block
// into a dataset of the planned number of rows. Contiguous, as a file written after the run: each
// block is one hyperslab write straight to its place in the file and the library holds no data
// between blocks (a chunked, extendible dataset costs about 20 KB of memory per open dataset and its
// chunk index; docs/performance.md). The dataset is closed between blocks and reopened by its
// address: an open dataset holds about 12 KB of HDF5 state, 550 MB for the 46 000 series of a
// 10 000-pipe network, while a reopen by address costs a few microseconds per block.
class AppendableDataset {
 public:
  AppendableDataset(hid_t file, H5::Group& group, const std::string& name, const std::string& units, hsize_t plannedRows,
                    hsize_t columns = 0)
      : file_(file), plannedRows_(plannedRows), columns_(columns) {
    const hsize_t dims[2] = {plannedRows, columns};
    H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(columns ? 2 : 1, dims));
    writeStringAttribute(dataset, "units", units);
    H5O_info_t info;
    if (H5Oget_info2(dataset.getId(), &info, H5O_INFO_BASIC) < 0) throw H5::DataSetIException("create", "no object address");
    address_ = info.addr;
  }

  void append(const double* values, hsize_t rows) {
    if (rows_ + rows > plannedRows_) {
      throw H5::DataSetIException("append", "more rows than the planned run records (" + std::to_string(plannedRows_) + ")");
    }
    const hsize_t offset[2] = {rows_, 0}, count[2] = {rows, columns_};
    const hid_t dataset = H5Oopen_by_addr(file_, address_);
    const hid_t fileSpace = dataset < 0 ? -1 : H5Dget_space(dataset);
    const hid_t memorySpace = H5Screate_simple(columns_ ? 2 : 1, count, nullptr);
    const bool written = fileSpace >= 0 && memorySpace >= 0 &&
                         H5Sselect_hyperslab(fileSpace, H5S_SELECT_SET, offset, nullptr, count, nullptr) >= 0 &&
                         H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memorySpace, fileSpace, H5P_DEFAULT, values) >= 0;
    if (memorySpace >= 0) H5Sclose(memorySpace);
    if (fileSpace >= 0) H5Sclose(fileSpace);
    if (dataset >= 0) H5Dclose(dataset);
    if (!written) throw H5::DataSetIException("append", "cannot write a block of " + std::to_string(rows) + " rows");
    rows_ += rows;
  }
  bool complete() const { return rows_ == plannedRows_; }

 private:
  hid_t file_;
  haddr_t address_ = 0;
  hsize_t rows_ = 0, plannedRows_ = 0, columns_ = 0;
};

struct ProfileDatasets {
  AppendableDataset time, head, flow;
};

}  // namespace

struct ResultsFile::Datasets {
  H5::H5File file;
  std::vector<AppendableDataset> series;  // in SampleBlock's series order
  std::vector<ProfileDatasets> profiles;  // [profile]
  std::vector<std::string> pipeNames;     // [pipe], for the envelope groups
};

ResultsFile::ResultsFile(const Simulation& simulation, const std::string& path, std::size_t samples, std::size_t profileRows)
    : datasets_(std::make_unique<Datasets>()) {
  const NetworkDefinition& network = simulation.network();
  const Recording& recording = simulation.recording();
  const hsize_t sampleRows = samples;
  H5::Exception::dontPrint();
  H5::H5File& file = datasets_->file;
  // A small metadata cache: the file's metadata is written once (the datasets are created up front
  // and each block only writes data), so HDF5's default adaptive cache of up to 32 MB, which grows
  // with the tens of thousands of object headers of a large network, buys nothing.
  H5::FileAccPropList access;
  H5AC_cache_config_t cache;
  cache.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  H5Pget_mdc_config(access.getId(), &cache);
  cache.set_initial_size = true;
  cache.initial_size = std::size_t{1} << 20;
  cache.min_size = std::size_t{1} << 20;
  cache.max_size = std::size_t{4} << 20;
  H5Pset_mdc_config(access.getId(), &cache);
  file = H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  std::vector<AppendableDataset>& series = datasets_->series;
  H5::Group root = file.openGroup("/");
  writeStringAttribute(root, "surge_version", SURGE_VERSION);
  writeStringAttribute(root, "network_name", network.name);
  writeStringAttribute(root, "network_file", network.sourceFile);
  writeStringAttribute(root, "network_yaml", network.sourceText);
  writeNumberAttribute(root, "time_step", simulation.plan().dt);
  writeStringAttribute(root, "units_note", "SI units throughout; each dataset has a `units` attribute");
  series.emplace_back(file.getId(), root, "time", "s", sampleRows);

  H5::Group nodes = file.createGroup("/nodes");
  for (const NodeDefinition& node : network.nodes) {
    H5::Group group = nodes.createGroup(node.name);
    writeStringAttribute(group, "type", nodeKindName(node.kind));
    series.emplace_back(file.getId(), group, "head", "m", sampleRows);
  }
  H5::Group pipes = file.createGroup("/pipes");
  for (const PipeDefinition& pipe : network.pipes) {
    datasets_->pipeNames.push_back(pipe.name);
    H5::Group group = pipes.createGroup(pipe.name);
    writeStringAttribute(group, "start_node", pipe.startNode);
    writeStringAttribute(group, "end_node", pipe.endNode);
    writeStringAttribute(group, "solver", solverName(network.solverOf(pipe)));
    writeStringAttribute(group, "friction", frictionName(network.frictionOf(pipe).model));
    series.emplace_back(file.getId(), group, "flow_start", "m^3/s", sampleRows);
    series.emplace_back(file.getId(), group, "flow_end", "m^3/s", sampleRows);
    series.emplace_back(file.getId(), group, "head_start", "m", sampleRows);
    series.emplace_back(file.getId(), group, "head_end", "m", sampleRows);
  }
  if (!recording.probes.empty()) {
    H5::Group probes = file.createGroup("/probes");
    for (const Recording::Probe& probe : recording.probes) {
      H5::Group group = probes.createGroup(probe.name);
      writeStringAttribute(group, "pipe", network.pipes[probe.pipe].name);
      writeNumberAttribute(group, "x", probe.position);
      series.emplace_back(file.getId(), group, "head", "m", sampleRows);
      series.emplace_back(file.getId(), group, "flow", "m^3/s", sampleRows);
    }
  }
  // An inline valve's `head` is its upstream side; the downstream side and the flow through it.
  for (const Recording::InlineValve& valve : recording.inlineValves) {
    H5::Group group = nodes.openGroup(network.nodes[valve.node].name);
    writeStringAttribute(group, "head_side", "upstream (pipe '" + network.pipes[valve.upstreamPipe].name + "')");
    series.emplace_back(file.getId(), group, "head_downstream", "m", sampleRows);
    series.emplace_back(file.getId(), group, "flow", "m^3/s", sampleRows);
  }
  for (const Recording::Profile& profile : recording.profiles) {
    H5::Group group = file.createGroup("/pipes/" + network.pipes[profile.pipe].name + "/profile");
    writeFixedSeries(group, "x", profile.position, "m");
    const hsize_t points = profile.position.size();
    datasets_->profiles.push_back({AppendableDataset(file.getId(), group, "time", "s", profileRows),
                                   AppendableDataset(file.getId(), group, "head", "m", profileRows, points),
                                   AppendableDataset(file.getId(), group, "flow", "m^3/s", profileRows, points)});
  }
}

ResultsFile::~ResultsFile() = default;

void ResultsFile::appendSamples(const SampleBlock& block) {
  for (std::size_t s = 0; s < datasets_->series.size(); ++s) datasets_->series[s].append(block.series(s), block.rows);
}

void ResultsFile::appendProfile(const ProfileBlock& block) {
  ProfileDatasets& profile = datasets_->profiles[block.profile];
  profile.time.append(block.time, block.rows);
  profile.head.append(block.head, block.rows);
  profile.flow.append(block.flow, block.rows);
}

void ResultsFile::finish(const Recording& recording) {
  H5::H5File& file = datasets_->file;
  bool complete = true;
  for (const AppendableDataset& series : datasets_->series) complete = complete && series.complete();
  for (const ProfileDatasets& profile : datasets_->profiles) complete = complete && profile.time.complete();
  if (!complete) throw H5::FileIException("finish", "fewer rows were recorded than the file was made for");
  for (const Recording::Envelope& envelope : recording.envelopes) {
    H5::Group group = file.createGroup("/pipes/" + datasets_->pipeNames[envelope.pipe] + "/envelope");
    writeFixedSeries(group, "x", envelope.position, "m");
    writeFixedSeries(group, "head_max", envelope.headMax, "m");
    writeFixedSeries(group, "head_min", envelope.headMin, "m");
  }
  datasets_->series.clear();
  datasets_->profiles.clear();
  file.close();
}

}  // namespace surge
