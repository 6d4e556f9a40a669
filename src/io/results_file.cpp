// results.h5: /time, /nodes/<name>/head (+ head_downstream, flow of an inline valve), /pipes/<name>/{flow_start,flow_end,head_start,head_end},
// /probes/<name>/{head,flow}, /pipes/<name>/profile/*, /pipes/<name>/envelope/*; a `units` attribute
// on every dataset; the input YAML and the program version on the root group. Time series are
// created at their planned size, each recorder block written into its place in the file. A pipe
// end's head is a hard link to the dataset of the head it equals (its node's, or an inline valve's
// downstream head; sampleSeriesSources in simulation/recorder.hpp).
//
// A 10 000-pipe network has 46 000 series and 100 000 attributes, so the per-object cost of HDF5
// is what this file's speed is made of (docs/performance.md §Output): objects are made through the
// C API with one string type, dataspace and property list each, and without modification times
// (which also makes two runs of the same network write the same bytes).
#include "io/results_file.hpp"

#include "simulation/recorder.hpp"

#include "surge/results_writer.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace surge {
namespace {

// The system's reason for the innermost failure on this thread's HDF5 error stack ("No space left on
// device", "File too large"), which the sec2 driver records in its message as error message = '…';
// empty when there is none.
std::string systemCauseOnErrorStack() {
  std::string cause;
  auto visit = [](unsigned, const H5E_error2_t* error, void* data) -> herr_t {
    std::string& found = *static_cast<std::string*>(data);
    const std::string description = error->desc ? error->desc : "";
    const std::string marker = "error message = '";
    const std::size_t begin = description.find(marker);
    if (found.empty() && begin != std::string::npos) {
      const std::size_t end = description.find('\'', begin + marker.size());
      found = description.substr(begin + marker.size(), end == std::string::npos ? std::string::npos : end - begin - marker.size());
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &cause);
  return cause;
}

// What an HDF5 call that failed is reported with: read at once, before another HDF5 call (the
// closing of the objects in scope, as the exception unwinds) clears the error stack.
std::string refusal() {
  const std::string cause = systemCauseOnErrorStack();
  return cause.empty() ? "the HDF5 library refused it" : "the HDF5 library refused it: " + cause;
}

// An HDF5 identifier closed when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const char* what) : id_(id), close_(close) {
    if (id < 0) throw H5::Exception(what, refusal());
  }
  ~Handle() { close_(id_); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const char* what) {
  if (status < 0) throw H5::Exception(what, refusal());
}

// The file's identifier, closed when it goes out of scope. Not H5::H5File: when a write of the file
// failed, HDF5 1.10 cannot close it (H5Fclose fails and leaves it open), and H5File's destructor
// then prints to the standard error; here that failure is silent, the error having been reported.
std::atomic<bool> fileLeftOpen{false};  // resultsFileLeftOpen()

herr_t closeFile(hid_t id) {
  const herr_t status = H5Fclose(id);
  if (status < 0) fileLeftOpen = true;
  return status;
}

struct FileIdentifier {
  hid_t id = H5I_INVALID_HID;
  ~FileIdentifier() {
    if (id >= 0) closeFile(id);
  }
};

// What every object of the file is made with, made once.
struct ObjectFactory {
  Handle stringType{H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy"};
  Handle scalar{H5Screate(H5S_SCALAR), H5Sclose, "H5Screate"};
  Handle groupCreation{H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "H5Pcreate"};
  // Series: contiguous, with their file space allocated when created and never filled, so that
  // each block goes straight to its bytes (AppendableDataset).
  Handle seriesCreation{H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate"};
  // Datasets written whole through HDF5 (grid positions, envelopes).
  Handle fixedCreation{H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate"};
  std::map<std::pair<hsize_t, hsize_t>, std::unique_ptr<Handle>> spaces;  // by (rows, columns)

  ObjectFactory() {
    check(H5Tset_size(stringType.get(), H5T_VARIABLE), "H5Tset_size");
    check(H5Pset_obj_track_times(groupCreation.get(), false), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(fixedCreation.get(), false), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(seriesCreation.get(), false), "H5Pset_obj_track_times");
    check(H5Pset_layout(seriesCreation.get(), H5D_CONTIGUOUS), "H5Pset_layout");
    check(H5Pset_alloc_time(seriesCreation.get(), H5D_ALLOC_TIME_EARLY), "H5Pset_alloc_time");
    check(H5Pset_fill_time(seriesCreation.get(), H5D_FILL_TIME_NEVER), "H5Pset_fill_time");
  }

  hid_t space(hsize_t rows, hsize_t columns) {
    std::unique_ptr<Handle>& space = spaces[{rows, columns}];
    if (!space) {
      const hsize_t dims[2] = {rows, columns};
      space = std::make_unique<Handle>(H5Screate_simple(columns ? 2 : 1, dims, nullptr), H5Sclose, "H5Screate_simple");
    }
    return space->get();
  }

  hid_t createGroup(hid_t parent, const std::string& name) {
    const hid_t group = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, groupCreation.get(), H5P_DEFAULT);
    if (group < 0) throw H5::GroupIException("createGroup", "cannot create group '" + name + "'");
    return group;
  }

  void writeString(hid_t object, const char* name, const std::string& value) {
    Handle attribute(H5Acreate2(object, name, stringType.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                     "H5Acreate2");
    const char* text = value.c_str();
    check(H5Awrite(attribute.get(), stringType.get(), &text), "H5Awrite");
  }

  void writeNumber(hid_t object, const char* name, double value) {
    Handle attribute(H5Acreate2(object, name, H5T_NATIVE_DOUBLE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                     "H5Acreate2");
    check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), "H5Awrite");
  }

  // A dataset known whole when it is written (grid positions, envelopes).
  void writeFixedSeries(hid_t group, const char* name, const std::vector<double>& values, const char* units) {
    Handle dataset(H5Dcreate2(group, name, H5T_NATIVE_DOUBLE, space(values.size(), 0), H5P_DEFAULT,
                              fixedCreation.get(), H5P_DEFAULT),
                   H5Dclose, "H5Dcreate2");
    if (!values.empty()) check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dwrite");
    writeString(dataset.get(), "units", units);
  }
};

// Writes `bytes` at `offset` of the file open as `descriptor`, whole (pwrite may write less).
void writeAt(int descriptor, const void* data, std::size_t bytes, off_t offset) {
  const char* cursor = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t written = pwrite(descriptor, cursor, bytes, offset);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw H5::FileIException("append", std::string("cannot write a block: ") + std::strerror(errno));
    cursor += written, bytes -= static_cast<std::size_t>(written), offset += written;
  }
}

// A time series of scalars (columns = 0) or of rows of `columns` values, written block by block
// into a dataset of the planned number of rows. The dataset is contiguous and its bytes are
// allocated when it is created, so H5Dget_offset gives where its rows lie in the file, and each
// block is one pwrite there (the file type is the native double, so memory and file bytes are the
// same). HDF5 holds nothing for it after creation: no open dataset (12 KB of library state each,
// 550 MB for the 46 000 series of a 10 000-pipe network) and no reopening per block.
class AppendableDataset {
 public:
  AppendableDataset(ObjectFactory& factory, hid_t group, const char* name, const char* units, hsize_t plannedRows,
                    hsize_t columns = 0)
      : plannedRows_(plannedRows), rowBytes_(sizeof(double) * (columns ? columns : 1)) {
    Handle dataset(H5Dcreate2(group, name, H5T_NATIVE_DOUBLE, factory.space(plannedRows, columns), H5P_DEFAULT,
                              factory.seriesCreation.get(), H5P_DEFAULT),
                   H5Dclose, "H5Dcreate2");
    factory.writeString(dataset.get(), "units", units);
    if (plannedRows * rowBytes_ > 0) {
      const haddr_t offset = H5Dget_offset(dataset.get());
      if (offset == HADDR_UNDEF) throw H5::DataSetIException("create", std::string("no file space for '") + name + "'");
      offset_ = static_cast<off_t>(offset);
    }
  }

  void append(int descriptor, const double* values, hsize_t rows) {
    if (rows_ + rows > plannedRows_) {
      throw H5::DataSetIException("append", "more rows than the planned run records (" + std::to_string(plannedRows_) + ")");
    }
    writeAt(descriptor, values, rows * rowBytes_, offset_ + static_cast<off_t>(rows_ * rowBytes_));
    rows_ += rows;
  }
  bool complete() const { return rows_ == plannedRows_; }

 private:
  off_t offset_ = 0;
  hsize_t rows_ = 0, plannedRows_ = 0, rowBytes_ = 0;
};

struct ProfileDatasets {
  AppendableDataset time, head, flow;
};

}  // namespace

struct ResultsFile::Datasets {
  FileIdentifier file;
  ObjectFactory factory;
  int descriptor = -1;                    // the same file, for the blocks' raw bytes
  // The datasets of the series that are their own source (sampleSeriesSources), in SampleBlock's
  // series order, and which series each is; the other series are hard links to their source's.
  std::vector<AppendableDataset> series;
  std::vector<std::size_t> seriesIndex;
  std::vector<ProfileDatasets> profiles;  // [profile]
  std::vector<std::string> pipeNames;     // [pipe], for the envelope groups
  ~Datasets() {
    if (descriptor >= 0) close(descriptor);
  }
};

ResultsFile::ResultsFile(const NetworkDefinition& network, double timeStep, const Recording& recording,
                         const std::string& path, std::size_t samples, std::size_t profileRows)
    : datasets_(std::make_unique<Datasets>()) {
  const hsize_t sampleRows = samples;
  H5::Exception::dontPrint();
  FileIdentifier& file = datasets_->file;
  ObjectFactory& factory = datasets_->factory;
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
  file.id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.getId());
  if (file.id < 0) throw H5::FileIException("H5Fcreate", refusal());
  datasets_->descriptor = open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (datasets_->descriptor < 0) throw H5::FileIException("open", std::string("cannot open for writing: ") + std::strerror(errno));
  // Each series is a dataset at its path, or for a pipe end's head a hard link to the dataset of
  // the series it equals by construction (sampleSeriesSources): the same values, stored and
  // written once (a 10 226-pipe network has 46 091 series and 25 639 sources).
  const std::vector<std::size_t> sources = sampleSeriesSources(network, recording);
  // A link is made from the open `nodes` group to the open pipe group, so that HDF5 looks up one
  // node's name and not three names from the root (by full paths the links took as long as the
  // datasets); the few whose source comes later (an inline valve's downstream head), at the end.
  hid_t nodesGroup = H5I_INVALID_HID;
  const std::size_t nodeCount = network.nodes.size();
  std::vector<std::string> seriesPath;  // [series], from the root
  std::vector<std::size_t> laterLinks;
  std::vector<AppendableDataset>& series = datasets_->series;
  auto addSeries = [&](hid_t group, const std::string& groupPath, const char* name, const char* units) {
    const std::size_t s = seriesPath.size();
    seriesPath.push_back(groupPath + name);
    const std::size_t source = sources[s];
    if (source != s && source >= 1 && source <= nodeCount) {
      const std::string inNodes = network.nodes[source - 1].name + "/head";
      check(H5Lcreate_hard(nodesGroup, inNodes.c_str(), group, name, H5P_DEFAULT, H5P_DEFAULT), "H5Lcreate_hard");
    } else if (source != s) {
      laterLinks.push_back(s);
    } else {
      series.emplace_back(factory, group, name, units, sampleRows);
      datasets_->seriesIndex.push_back(s);
    }
  };
  const hid_t root = file.id;
  factory.writeString(root, "surge_version", SURGE_VERSION);
  factory.writeString(root, "network_name", network.name);
  factory.writeString(root, "network_file", network.sourceFile);
  factory.writeString(root, "network_yaml", network.sourceText);
  factory.writeNumber(root, "time_step", timeStep);
  factory.writeString(root, "units_note", "SI units throughout; each dataset has a `units` attribute");
  addSeries(root, "/", "time", "s");

  Handle nodes(factory.createGroup(root, "nodes"), H5Gclose, "H5Gcreate2");
  nodesGroup = nodes.get();
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    const NodeDefinition& node = network.nodes[n];
    Handle group(factory.createGroup(nodes.get(), node.name), H5Gclose, "H5Gcreate2");
    factory.writeString(group.get(), "type", nodeKindName(node.kind));
    addSeries(group.get(), "/nodes/" + node.name + "/", "head", "m");
  }
  Handle pipes(factory.createGroup(root, "pipes"), H5Gclose, "H5Gcreate2");
  for (const PipeDefinition& pipe : network.pipes) {
    datasets_->pipeNames.push_back(pipe.name);
    Handle group(factory.createGroup(pipes.get(), pipe.name), H5Gclose, "H5Gcreate2");
    factory.writeString(group.get(), "start_node", pipe.startNode);
    factory.writeString(group.get(), "end_node", pipe.endNode);
    factory.writeString(group.get(), "solver", solverName(network.solverOf(pipe)));
    factory.writeString(group.get(), "friction", frictionName(network.frictionOf(pipe).model));
    const std::string path = "/pipes/" + pipe.name + "/";
    addSeries(group.get(), path, "flow_start", "m^3/s");
    addSeries(group.get(), path, "flow_end", "m^3/s");
    addSeries(group.get(), path, "head_start", "m");
    addSeries(group.get(), path, "head_end", "m");
  }
  if (!recording.probes.empty()) {
    Handle probes(factory.createGroup(root, "probes"), H5Gclose, "H5Gcreate2");
    for (const Recording::Probe& probe : recording.probes) {
      Handle group(factory.createGroup(probes.get(), probe.name), H5Gclose, "H5Gcreate2");
      factory.writeString(group.get(), "pipe", network.pipes[probe.pipe].name);
      factory.writeNumber(group.get(), "x", probe.position);
      const std::string path = "/probes/" + probe.name + "/";
      addSeries(group.get(), path, "head", "m");
      addSeries(group.get(), path, "flow", "m^3/s");
    }
  }
  // An inline valve's `head` is its upstream side; the downstream side and the flow through it.
  for (const Recording::InlineValve& valve : recording.inlineValves) {
    Handle group(H5Gopen2(nodes.get(), network.nodes[valve.node].name.c_str(), H5P_DEFAULT), H5Gclose, "H5Gopen2");
    factory.writeString(group.get(), "head_side", "upstream (pipe '" + network.pipes[valve.upstreamPipe].name + "')");
    const std::string path = "/nodes/" + network.nodes[valve.node].name + "/";
    addSeries(group.get(), path, "head_downstream", "m");
    addSeries(group.get(), path, "flow", "m^3/s");
  }
  for (const std::size_t s : laterLinks) {
    check(H5Lcreate_hard(root, seriesPath[sources[s]].c_str(), root, seriesPath[s].c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "H5Lcreate_hard");
  }
  for (const Recording::Profile& profile : recording.profiles) {
    Handle pipe(H5Gopen2(pipes.get(), network.pipes[profile.pipe].name.c_str(), H5P_DEFAULT), H5Gclose, "H5Gopen2");
    Handle group(factory.createGroup(pipe.get(), "profile"), H5Gclose, "H5Gcreate2");
    factory.writeFixedSeries(group.get(), "x", profile.position, "m");
    const hsize_t points = profile.position.size();
    datasets_->profiles.push_back({AppendableDataset(factory, group.get(), "time", "s", profileRows),
                                   AppendableDataset(factory, group.get(), "head", "m", profileRows, points),
                                   AppendableDataset(factory, group.get(), "flow", "m^3/s", profileRows, points)});
  }
  // Everything HDF5 holds goes to the file before the first block is written around it.
  check(H5Fflush(file.id, H5F_SCOPE_LOCAL), "H5Fflush");
}

ResultsFile::~ResultsFile() = default;

void ResultsFile::appendSamples(const SampleBlock& block) {
  const int descriptor = datasets_->descriptor;
  for (std::size_t k = 0; k < datasets_->series.size(); ++k) {
    datasets_->series[k].append(descriptor, block.series(datasets_->seriesIndex[k]), block.rows);
  }
}

void ResultsFile::appendProfile(const ProfileBlock& block) {
  const int descriptor = datasets_->descriptor;
  ProfileDatasets& profile = datasets_->profiles[block.profile];
  profile.time.append(descriptor, block.time, block.rows);
  profile.head.append(descriptor, block.head, block.rows);
  profile.flow.append(descriptor, block.flow, block.rows);
}

void ResultsFile::finish(const Recording& recording) {
  FileIdentifier& file = datasets_->file;
  ObjectFactory& factory = datasets_->factory;
  bool complete = true;
  for (const AppendableDataset& series : datasets_->series) complete = complete && series.complete();
  for (const ProfileDatasets& profile : datasets_->profiles) complete = complete && profile.time.complete();
  if (!complete) throw H5::FileIException("finish", "fewer rows were recorded than the file was made for");
  if (close(std::exchange(datasets_->descriptor, -1)) != 0) {
    throw H5::FileIException("finish", std::string("cannot write the blocks: ") + std::strerror(errno));
  }
  if (!recording.envelopes.empty()) {
    Handle pipes(H5Gopen2(file.id, "pipes", H5P_DEFAULT), H5Gclose, "H5Gopen2");
    for (const Recording::Envelope& envelope : recording.envelopes) {
      Handle pipe(H5Gopen2(pipes.get(), datasets_->pipeNames[envelope.pipe].c_str(), H5P_DEFAULT), H5Gclose, "H5Gopen2");
      Handle group(factory.createGroup(pipe.get(), "envelope"), H5Gclose, "H5Gcreate2");
      factory.writeFixedSeries(group.get(), "x", envelope.position, "m");
      factory.writeFixedSeries(group.get(), "head_max", envelope.headMax, "m");
      factory.writeFixedSeries(group.get(), "head_min", envelope.headMin, "m");
    }
  }
  datasets_->series.clear();
  datasets_->profiles.clear();
  check(closeFile(std::exchange(file.id, H5I_INVALID_HID)), "H5Fclose");
}

bool resultsFileLeftOpen() { return fileLeftOpen; }

}  // namespace surge
