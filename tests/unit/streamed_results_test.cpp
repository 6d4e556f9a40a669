// results.h5 streamed during the run (issue #8, "output never dominates"): the same file as the one
// written from the in-memory recording, the exact number of rows for durations that are not whole
// blocks, recorder buffers that do not grow with the number of steps, and full histories.
#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <set>
#include <thread>
#include <utility>

#include "surge/results_writer.hpp"
#include "test_networks.hpp"

namespace surge {
namespace {

namespace fs = std::filesystem;

fs::path scratchDirectory(const std::string& name) {
  const fs::path directory = fs::temp_directory_path() / ("surge_stream_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  return directory;
}

struct Dataset {
  std::vector<hsize_t> shape;
  std::vector<double> values;
  std::string units;
  std::string address;  // the object's identity (ObjectIdentity): equal for two names of one dataset
};

std::string stringAttribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute attribute = object.openAttribute(name);
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

// Every dataset of a file by path, with its values and `units`, and every string attribute of groups.
struct FileContents {
  std::map<std::string, Dataset> datasets;
  std::map<std::string, std::string> groupAttributes;  // "path@name" → value
};

// The identity of an HDF5 object: its header's address (HDF5 1.10), its token (1.12 on), as bytes.
using ObjectIdentity = std::string;

struct VisitedLink {
  std::string name;
  H5O_type_t type;
  ObjectIdentity address;
};

// Every link, not every object: a pipe end's head is a hard link to its node's head dataset, one
// object under two names, which H5Ovisit (and h5py's visititems) would report once.
herr_t collectLink(hid_t root, const char* name, const H5L_info_t*, void* data) {
  std::vector<VisitedLink>& links = *static_cast<std::vector<VisitedLink>*>(data);
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  if (H5Oget_info_by_name3(root, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return -1;
  const ObjectIdentity identity(reinterpret_cast<const char*>(&info.token), sizeof(info.token));
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(root, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return -1;
  const ObjectIdentity identity(reinterpret_cast<const char*>(&info.addr), sizeof(info.addr));
#endif
  links.push_back({name, info.type, identity});
  return 0;
}

FileContents readContents(const fs::path& path) {
  H5::H5File file(path.string(), H5F_ACC_RDONLY);
  std::vector<VisitedLink> objects;
  if (H5Lvisit(file.getId(), H5_INDEX_NAME, H5_ITER_INC, collectLink, &objects) < 0) throw std::runtime_error("H5Lvisit failed");
  FileContents contents;
  for (const auto& [name, type, address] : objects) {
    if (type == H5O_TYPE_DATASET) {
      const H5::DataSet dataset = file.openDataSet(name);
      Dataset read;
      const H5::DataSpace space = dataset.getSpace();
      read.shape.resize(space.getSimpleExtentNdims());
      space.getSimpleExtentDims(read.shape.data());
      read.values.resize(space.getSimpleExtentNpoints());
      if (!read.values.empty()) dataset.read(read.values.data(), H5::PredType::NATIVE_DOUBLE);
      read.units = stringAttribute(dataset, "units");
      read.address = address;
      contents.datasets[name] = std::move(read);
    } else if (type == H5O_TYPE_GROUP) {
      const H5::Group group = file.openGroup(name);
      for (int a = 0; a < group.getNumAttrs(); ++a) {
        const H5::Attribute attribute = group.openAttribute(static_cast<unsigned>(a));
        if (attribute.getTypeClass() == H5T_STRING) contents.groupAttributes[name + "@" + attribute.getName()] = stringAttribute(group, attribute.getName());
      }
    }
  }
  return contents;
}

// The reference rig with a profile of its pipe every 1e-3 s (1001 rows: not a whole number of
// blocks) beside its probe and envelope, shortened to keep the test quick.
NetworkDefinition referenceRigWithProfile(double duration) {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml"));
  network.outputs.profilePipes = {{"pipe", {}}};
  network.outputs.profileInterval = 1e-3;
  network.duration = duration;
  return network;
}

// The same datasets with the same shapes, units and values, bit for bit (the same deterministic run).
void expectSameContents(const FileContents& expected, const FileContents& actual) {
  ASSERT_EQ(expected.datasets.size(), actual.datasets.size());
  for (const auto& [name, dataset] : expected.datasets) {
    ASSERT_TRUE(actual.datasets.count(name)) << name;
    const Dataset& other = actual.datasets.at(name);
    EXPECT_EQ(dataset.shape, other.shape) << name;
    EXPECT_EQ(dataset.units, other.units) << name;
    EXPECT_EQ(dataset.values, other.values) << name;
    EXPECT_FALSE(dataset.units.empty()) << name;
  }
  EXPECT_EQ(expected.groupAttributes, actual.groupAttributes);
}

// Runs the same network in memory (`inMemory`) and streamed (`streamed`), into directory/memory and
// directory/streamed.
void writeBothWays(const fs::path& directory, Simulation& inMemory, Simulation& streamed) {
  inMemory.run();
  writeRunOutputs(inMemory, (directory / "memory").string());
  StreamedRunOutputs outputs(streamed, (directory / "streamed").string());
  streamed.run();
  outputs.commit();
}

TEST(StreamedResults, SameFileAsWrittenFromTheInMemoryRecording) {
  const fs::path directory = scratchDirectory("same");
  const NetworkDefinition network = referenceRigWithProfile(0.5);
  Simulation inMemory(network), streamed(network);
  writeBothWays(directory, inMemory, streamed);
  const FileContents expected = readContents(directory / "memory" / "results.h5");
  const FileContents actual = readContents(directory / "streamed" / "results.h5");
  expectSameContents(expected, actual);
  // And the values are those of the in-memory Recording, so neither file depends on how it was written.
  const Recording& recording = inMemory.recording();
  EXPECT_EQ(actual.datasets.at("time").values, recording.time);
  EXPECT_EQ(actual.datasets.at("nodes/valve/head").values, recording.nodeHead[inMemory.nodeIndex("valve")]);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/flow_end").values, recording.pipeEnds[0].flowEnd);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/head_start").values, recording.pipeEnds[0].headStart);
  EXPECT_EQ(actual.datasets.at("probes/midpoint/head").values, recording.probes[0].head);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/profile/time").values, recording.profiles[0].time);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/profile/head").values, recording.profiles[0].head);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/profile/flow").values, recording.profiles[0].flow);
  EXPECT_EQ(actual.datasets.at("pipes/pipe/envelope/head_max").values, recording.envelopes[0].headMax);
  const std::vector<hsize_t> profileShape{recording.profiles[0].time.size(), recording.profiles[0].position.size()};
  EXPECT_EQ(actual.datasets.at("pipes/pipe/profile/head").shape, profileShape);
  // While streaming, the series stay out of memory; what is O(network) stays.
  EXPECT_TRUE(streamed.recording().time.empty());
  EXPECT_TRUE(streamed.recording().profiles[0].head.empty());
  EXPECT_EQ(streamed.recording().envelopes[0].headMax, recording.envelopes[0].headMax);
  EXPECT_FALSE(fs::exists(directory / "streamed" / ".results.h5.partial"));
  fs::remove_all(directory);
}

// An inline valve adds two series to its node (head_downstream, flow) that travel in the same blocks.
TEST(StreamedResults, InlineValveSeriesStreamLikeTheOthers) {
  const fs::path directory = scratchDirectory("inline");
  const NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/inline_valve.yaml"));
  Simulation inMemory(network), streamed(network);
  writeBothWays(directory, inMemory, streamed);
  const FileContents actual = readContents(directory / "streamed" / "results.h5");
  expectSameContents(readContents(directory / "memory" / "results.h5"), actual);
  const Recording& recording = inMemory.recording();
  ASSERT_EQ(recording.inlineValves.size(), 1U);
  const std::string valve = network.nodes[recording.inlineValves[0].node].name;
  EXPECT_EQ(actual.datasets.at("nodes/" + valve + "/head_downstream").values, recording.inlineValves[0].headDownstream);
  EXPECT_EQ(actual.datasets.at("nodes/" + valve + "/flow").values, recording.inlineValves[0].flow);
  EXPECT_EQ(actual.datasets.at("nodes/" + valve + "/flow").units, "m^3/s");
  // And they are what they say: at t = 0 the steady state's downstream head and valve flow (the
  // first row is the initial state, which the steady solve sets exactly).
  const int node = recording.inlineValves[0].node;
  EXPECT_EQ(actual.datasets.at("nodes/" + valve + "/head_downstream").values.front(), inMemory.steadyState().downstreamHead[node]);
  EXPECT_DOUBLE_EQ(actual.datasets.at("nodes/" + valve + "/flow").values.front(), inMemory.steadyState().valveFlow[node]);
  fs::remove_all(directory);
}

// A pipe end's head equals the head of the node it meets (for the downstream side of an inline valve,
// the valve's downstream head) at every step, so results.h5 stores it once: /pipes/<pipe>/head_start
// and head_end are hard links to that dataset, and every other series is a dataset of its own.
void expectPipeEndHeadsLinkedToTheirSources(const NetworkDefinition& network, bool downstreamEndsAtValve);

// Both orientations of the pipe downstream of the valve: as shipped it starts at the valve; reversed
// (from the lower reservoir to the valve, its flow negative) it ends there.
TEST(StreamedResults, PipeEndHeadsAreHardLinksToTheHeadsTheyEqual) {
  const NetworkDefinition shipped = loadNetworkFile(testing::sourcePath("networks/inline_valve.yaml"));
  NetworkDefinition reversed = shipped;
  for (PipeDefinition& pipe : reversed.pipes) {
    if (pipe.name == "downstream") std::swap(pipe.startNode, pipe.endNode);
  }
  for (const NetworkDefinition* network : {&shipped, static_cast<const NetworkDefinition*>(&reversed)}) {
    SCOPED_TRACE(network == &shipped ? "as shipped" : "downstream pipe reversed");
    expectPipeEndHeadsLinkedToTheirSources(*network, network == &reversed);
  }
}

void expectPipeEndHeadsLinkedToTheirSources(const NetworkDefinition& network, bool downstreamEndsAtValve) {
  const fs::path directory = scratchDirectory("links");
  Simulation inMemory(network), streamed(network);
  writeBothWays(directory, inMemory, streamed);
  const FileContents contents = readContents(directory / "streamed" / "results.h5");
  // The recorder's own series (each pipe end's head taken from its source's column; that the
  // segments' end heads are those values is ShippedNetwork.PipeEndHeadsAreTheirNodesHeadsAtEveryStep).
  const Recording& recording = inMemory.recording();
  ASSERT_EQ(recording.inlineValves.size(), 1U);
  const Recording::InlineValve& valve = recording.inlineValves[0];
  ASSERT_EQ(valve.downstreamEndsAtValve, downstreamEndsAtValve);
  const std::string valveName = network.nodes[valve.node].name;
  auto address = [&](const std::string& path) { return contents.datasets.at(path).address; };
  std::set<std::string> distinct;
  for (const auto& [name, dataset] : contents.datasets) {
    if (name.find("/profile/") == std::string::npos && name.find("/envelope/") == std::string::npos) distinct.insert(dataset.address);
  }
  std::size_t linked = 0;
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    const PipeDefinition& pipe = network.pipes[p];
    const std::string path = "pipes/" + pipe.name + "/";
    std::string startSource = "nodes/" + pipe.startNode + "/head", endSource = "nodes/" + pipe.endNode + "/head";
    if (static_cast<int>(p) == valve.downstreamPipe) {
      (valve.downstreamEndsAtValve ? endSource : startSource) = "nodes/" + valveName + "/head_downstream";
    }
    EXPECT_EQ(address(path + "head_start"), address(startSource)) << pipe.name;
    EXPECT_EQ(address(path + "head_end"), address(endSource)) << pipe.name;
    EXPECT_NE(address(path + "flow_start"), address(path + "flow_end")) << pipe.name;
    EXPECT_EQ(contents.datasets.at(path + "head_start").values, recording.pipeEnds[p].headStart) << pipe.name;
    EXPECT_EQ(contents.datasets.at(path + "head_end").values, recording.pipeEnds[p].headEnd) << pipe.name;
    linked += 2;
  }
  // Time, the node heads, two flows a pipe, the probes' and the valve's series: one object each.
  const std::size_t series = SampleBlock::seriesCount(network.nodes.size(), network.pipes.size(), recording.probes.size(),
                                                      recording.inlineValves.size());
  EXPECT_EQ(distinct.size(), series - linked);
  fs::remove_all(directory);
}

// Counts what reaches a sink, to check block sizes and row counts without a file.
class CountingSink final : public RecordingSink {
 public:
  std::size_t sampleRows = 0, largestSampleBlock = 0, blocks = 0;
  std::vector<double> lastTimes, times, secondNodeHeads;  // every block's times and node 1's heads
  std::vector<double> firstPipeEnds[4];  // pipe 0's series, in SampleBlock::PipeEnd order
  std::vector<double> firstProbe[2];     // probe 0's head and flow
  std::map<std::size_t, std::size_t> profileRows;
  void appendSamples(const SampleBlock& block) override {
    sampleRows += block.rows;
    times.insert(times.end(), block.time(), block.time() + block.rows);
    if (block.nodes > 1) secondNodeHeads.insert(secondNodeHeads.end(), block.nodeHead(1), block.nodeHead(1) + block.rows);
    for (const SampleBlock::PipeEnd end : {SampleBlock::flowStart, SampleBlock::flowEnd, SampleBlock::headStart, SampleBlock::headEnd}) {
      if (block.pipes > 0) firstPipeEnds[end].insert(firstPipeEnds[end].end(), block.pipeEnd(0, end), block.pipeEnd(0, end) + block.rows);
    }
    for (const SampleBlock::ProbeValue value : {SampleBlock::probeHead, SampleBlock::probeFlow}) {
      if (block.probes > 0) firstProbe[value].insert(firstProbe[value].end(), block.probe(0, value), block.probe(0, value) + block.rows);
    }
    largestSampleBlock = std::max(largestSampleBlock, block.rows);
    ++blocks;
    lastTimes.assign(block.time(), block.time() + block.rows);
  }
  void appendProfile(const ProfileBlock& block) override { profileRows[block.profile] += block.rows; }
};

// Samples at steps 0, k, 2k, ... and at the last step when it is not a multiple of k (docs/cli.md).
std::size_t expectedSamples(long steps, long stride) { return steps / stride + 1 + (steps % stride != 0 ? 1 : 0); }

TEST(StreamedResults, ExactNumberOfRowsWhenTheRunIsNotWholeBlocks) {
  const fs::path directory = scratchDirectory("rows");
  // 0.1 s: 6250 steps, k = 6 → 1042 samples + the last step = 1043 rows, 1.02 blocks of 1024;
  // profiles of every pipe at every step (full history): 6251 rows, 36.3 blocks of 172.
  NetworkDefinition network = referenceRigWithProfile(0.1);
  RunOverrides overrides;
  overrides.recordAll = true;
  applyOverrides(network, overrides);
  Simulation simulation(network);
  const long steps = simulation.plan().steps, stride = simulation.recording().sampleStride;
  const std::size_t samples = expectedSamples(steps, stride);
  const Recording& layout = simulation.recording();
  ASSERT_NE(samples % layout.sampleRowsPerBlock, 0u) << "the case must end in a partial block";
  ASSERT_NE((steps + 1) % layout.profileRowsPerBlock, 0u);
  {
    StreamedRunOutputs outputs(simulation, directory.string());
    simulation.run();
    outputs.commit();
  }
  const FileContents contents = readContents(directory / "results.h5");
  const Dataset& time = contents.datasets.at("time");
  ASSERT_EQ(time.values.size(), samples);
  EXPECT_DOUBLE_EQ(time.values.back(), steps * simulation.plan().dt);
  EXPECT_EQ(contents.datasets.at("nodes/valve/head").values.size(), samples);
  EXPECT_EQ(contents.datasets.at("probes/midpoint/flow").values.size(), samples);
  const Dataset& profile = contents.datasets.at("pipes/pipe/profile/head");
  const std::vector<hsize_t> shape{static_cast<hsize_t>(steps + 1), static_cast<hsize_t>(simulation.plan().pipes[0].reaches + 1)};
  EXPECT_EQ(profile.shape, shape);
  EXPECT_EQ(contents.datasets.at("pipes/pipe/profile/time").values.size(), static_cast<std::size_t>(steps + 1));
  // The last profile row is the final state.
  const std::span<const double> heads = simulation.pipeHeads(0);
  EXPECT_TRUE(std::equal(heads.begin(), heads.end(), profile.values.end() - static_cast<long>(heads.size())));
  fs::remove_all(directory);
}

// Streams `simulation`'s run into `out` and returns the bytes of the committed results.h5.
std::string streamedFileBytes(Simulation& simulation, const fs::path& out, FileWork work = FileWork::alongside) {
  StreamedRunOutputs outputs(simulation, out.string(), work);
  simulation.run();
  outputs.commit();
  std::ifstream file(out / "results.h5", std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// results.h5 carries no modification times, so the same run writes the same bytes: a file can be
// compared with `cmp` or hashed in a regression suite.
TEST(StreamedResults, TwoRunsOfANetworkWriteTheSameBytes) {
  const fs::path directory = scratchDirectory("bytes");
  std::string bytes[2];
  for (int run = 0; run < 2; ++run) {
    Simulation simulation(referenceRigWithProfile(0.05));
    bytes[run] = streamedFileBytes(simulation, directory / std::to_string(run));
    // HDF5 keeps times in whole seconds: the second run starts in another second.
    if (run == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  }
  EXPECT_GT(bytes[0].size(), 10000u);
  EXPECT_TRUE(bytes[0] == bytes[1]) << "the two files differ";
  fs::remove_all(directory);
}

// The 182-pipe grid of networks/large, run for `duration` s.
NetworkDefinition gridOf(double duration) {
  NetworkDefinition grid = loadNetworkFile(testing::sourcePath("networks/large/grid_10x10.yaml"));
  RunOverrides overrides;
  overrides.duration = duration;
  applyOverrides(grid, overrides);
  return grid;
}

// results.h5 is created on a thread of its own while the run steps (FileWork::alongside), or on the
// run's thread before the first step (FileWork::onRunThread, and where no thread can be had;
// results_writer.cpp). Every way writes the same bytes: the 182-pipe grid alongside on one thread,
// before the run on every hardware thread, and alongside on every hardware thread (the default,
// where the file's thread shares the cores with the workers); the thread count does not change the
// results (determinism_test.cpp).
TEST(StreamedResults, FileCreatedAlongsideTheRunIsTheFileCreatedBeforeIt) {
  const NetworkDefinition grid = gridOf(0.2);
  const int allThreads = static_cast<int>(
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), grid.pipes.size()));
  const fs::path directory = scratchDirectory("alongside");
  const std::pair<int, FileWork> runs[] = {
      {1, FileWork::alongside}, {allThreads, FileWork::onRunThread}, {allThreads, FileWork::alongside}};
  std::string bytes[3];
  for (int run = 0; run < 3; ++run) {
    Simulation simulation(grid);
    simulation.setThreads(runs[run].first);
    ASSERT_EQ(simulation.threads(), runs[run].first);
    bytes[run] = streamedFileBytes(simulation, directory / std::to_string(run), runs[run].second);
  }
  EXPECT_GT(bytes[0].size(), 100000u);
  EXPECT_TRUE(bytes[0] == bytes[1]) << "the file created alongside the run differs from the one created before it";
  EXPECT_TRUE(bytes[0] == bytes[2]) << "the file created alongside a run on every hardware thread differs";
  fs::remove_all(directory);
}

// `surge run` starts the outputs from the network, before its Simulation is set up, so that the file
// is made while the steady state is solved; attach() then hands the simulation over. Same bytes as
// outputs made from the simulation, on either kind of file work; nothing left when no simulation is
// attached, or a simulation of another network is refused.
TEST(StreamedResults, OutputsStartedBeforeTheSimulationWriteTheSameFile) {
  const NetworkDefinition grid = gridOf(0.2);
  const fs::path directory = scratchDirectory("before");
  Simulation reference(grid);
  const std::string expected = streamedFileBytes(reference, directory / "reference");
  for (const FileWork work : {FileWork::alongside, FileWork::onRunThread}) {
    const fs::path out = directory / (work == FileWork::alongside ? "alongside" : "on_run_thread");
    StreamedRunOutputs outputs(grid, out.string(), work);
    Simulation simulation(grid);
    outputs.attach(simulation);
    simulation.run();
    outputs.commit();
    std::ifstream file(out / "results.h5", std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    EXPECT_GT(bytes.size(), 100000u);
    EXPECT_TRUE(bytes == expected) << "the file started before the simulation differs";
    const std::vector<std::pair<std::string, double>>& stages = simulation.stageSeconds();
    EXPECT_TRUE(std::any_of(stages.begin(), stages.end(), [](const auto& stage) { return stage.first == "results_file_create"; }));
  }
  {
    StreamedRunOutputs abandoned(grid, (directory / "abandoned").string());
  }
  EXPECT_FALSE(fs::exists(directory / "abandoned"));
  {
    StreamedRunOutputs outputs(grid, (directory / "other").string());
    Simulation other(referenceRigWithProfile(0.02));
    EXPECT_THROW(outputs.attach(other), std::logic_error);
  }
  EXPECT_FALSE(fs::exists(directory / "other"));
  // The same counts, one pipe the other way round: its ends' heads would link to the wrong nodes.
  // Refused before the simulation streams anywhere, so it still records in memory.
  NetworkDefinition reversed = grid;
  std::swap(reversed.pipes[3].startNode, reversed.pipes[3].endNode);
  {
    StreamedRunOutputs outputs(grid, (directory / "reversed").string());
    Simulation other(reversed);
    EXPECT_THROW(outputs.attach(other), std::logic_error);
    other.run();
    EXPECT_EQ(other.recording().time.size(), other.recording().plannedSamples);
  }
  EXPECT_FALSE(fs::exists(directory / "reversed"));
  fs::remove_all(directory);
}

// The reference rig sampled at every step, with its profile, for `duration` s: many blocks handed on
// while it steps (62 500 rows a second, 1024 a block).
NetworkDefinition referenceRigSampledEveryStep(double duration) {
  NetworkDefinition network = referenceRigWithProfile(duration);
  RunOverrides overrides;
  overrides.samplingInterval = 1e-9;
  applyOverrides(network, overrides);
  return network;
}

// A sink that keeps each block, as the file's thread does (RecordingSink::takeSamples), until the
// next one arrives, and only then reads it: it checks that the recorder filled another storage
// meanwhile, leaving the kept block as it was handed on.
class KeepingSink final : public RecordingSink {
 public:
  std::vector<double> times, valveHeads, flowEnds;  // series 0, node 1 and pipe 0's flowEnd
  std::set<const SampleStorage*> storages;         // every storage handed on
  std::size_t blocks = 0, blocksChanged = 0;
  bool keepsSampleBlocks() const override { return true; }
  void appendSamples(const SampleBlock&) override { ADD_FAILURE() << "a keeping sink gets its blocks by takeSamples"; }
  void appendProfile(const ProfileBlock&) override {}
  std::shared_ptr<SampleStorage> takeSamples(const SampleBlock& block, std::shared_ptr<SampleStorage> storage) override {
    storages.insert(storage.get());
    std::shared_ptr<SampleStorage> previous = readKept();
    kept_ = block;
    keptStorage_ = std::move(storage);
    keptCopy_ = seriesOf(block);
    ++blocks;
    return previous;  // null the first time: the recorder's second storage
  }
  // The last block kept, read (once the run is over).
  void readLast() { (void)readKept(); }

 private:
  SampleBlock kept_{};
  std::shared_ptr<SampleStorage> keptStorage_;
  std::vector<std::vector<double>> keptCopy_;
  static std::vector<std::vector<double>> seriesOf(const SampleBlock& block) {
    std::vector<std::vector<double>> series;
    for (const double* values : {block.time(), block.nodeHead(1), block.pipeEnd(0, SampleBlock::flowEnd)}) {
      series.emplace_back(values, values + block.rows);
    }
    return series;
  }
  std::shared_ptr<SampleStorage> readKept() {
    if (!keptStorage_) return nullptr;
    const std::vector<std::vector<double>> now = seriesOf(kept_);
    if (now != keptCopy_) ++blocksChanged;
    times.insert(times.end(), now[0].begin(), now[0].end());
    valveHeads.insert(valveHeads.end(), now[1].begin(), now[1].end());
    flowEnds.insert(flowEnds.end(), now[2].begin(), now[2].end());
    return std::move(keptStorage_);
  }
};

// The recorder alternates between two storages for a sink that keeps blocks: each block stays as it
// was handed on while the next fills, the series are every row in order (the in-memory run's, bit
// for bit), and the second storage is made before the first step, not in the run.
TEST(StreamedResults, ASinkThatKeepsBlocksGetsThemWholeFromTwoStorages) {
  const NetworkDefinition network = referenceRigSampledEveryStep(0.05);  // 3126 rows: 3 blocks of 1024, and the last
  Simulation inMemory(network), streamed(network);
  inMemory.run();
  ASSERT_EQ(streamed.recording().sampleRowsPerBlock, 1024u);
  const std::size_t oneStorage = streamed.recordingBufferBytes();
  KeepingSink sink;
  streamed.streamRecordingTo(sink);
  const std::size_t twoStorages = streamed.recordingBufferBytes();
  EXPECT_GT(twoStorages, oneStorage);
  streamed.run();
  (void)streamed.recording();  // hands the last block on
  sink.readLast();
  EXPECT_EQ(streamed.recordingBufferBytes(), twoStorages) << "a storage was made during the run";
  EXPECT_EQ(sink.blocks, 4u);
  EXPECT_EQ(sink.storages.size(), 2u);
  EXPECT_EQ(sink.blocksChanged, 0u) << "the recorder wrote into a block the sink kept";
  EXPECT_EQ(sink.times, inMemory.recording().time);
  EXPECT_EQ(sink.valveHeads, inMemory.recording().nodeHead[1]);
  EXPECT_EQ(sink.flowEnds, inMemory.recording().pipeEnds[0].flowEnd);
}

// Alongside, the blocks are written on the file's thread from the recorder's two storages while the
// run steps (results_writer.cpp); written on the run's thread instead, they make the same bytes: the
// rig, one pipe, runs on one thread either way.
TEST(StreamedResults, BlocksWrittenAlongsideTheRunAreTheBlocksWrittenOnItsThread) {
  const fs::path directory = scratchDirectory("blocks_alongside");
  std::string bytes[2];
  for (const FileWork work : {FileWork::alongside, FileWork::onRunThread}) {
    Simulation simulation(referenceRigSampledEveryStep(0.2));
    const int run = work == FileWork::alongside ? 0 : 1;
    bytes[run] = streamedFileBytes(simulation, directory / std::to_string(run), work);
    EXPECT_EQ(simulation.recording().sampleRowsPerBlock, 1024u);
    EXPECT_EQ(simulation.recording().plannedSamples, 12501u);  // 12 blocks handed on during the run, and the last
  }
  EXPECT_GT(bytes[0].size(), 500000u);
  EXPECT_TRUE(bytes[0] == bytes[1]) << "the blocks written on the file's thread differ";
  fs::remove_all(directory);
}

// A write that fails in the middle of the run (here past a file-size limit, RLIMIT_FSIZE, set once
// the run has taken 3000 steps and the file is made; a full disk fails the same way) is an OutputError naming results.h5,
// from the block after it or from commit(), on the run's thread or the file's; and nothing of the
// run is left behind.
TEST(StreamedResults, AWriteThatFailsDuringTheRunIsAnOutputErrorAndLeavesNothing) {
  const fs::path directory = scratchDirectory("write_fails");
  rlimit unlimited{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &unlimited), 0);
  // Past the limit a write fails with EFBIG, once SIGXFSZ (which would end the process) is ignored.
  const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
  for (const FileWork work : {FileWork::alongside, FileWork::onRunThread}) {
    SCOPED_TRACE(work == FileWork::alongside ? "alongside" : "on the run's thread");
    std::string message;
    try {
      Simulation simulation(referenceRigSampledEveryStep(0.5));
      StreamedRunOutputs outputs(simulation, directory.string(), work);
      const fs::path partial = directory / ".results.h5.partial";
      bool limited = false;
      simulation.run([&](long step, long) {
        if (step < 3000 || limited) return;
        // Only once the file is made: HDF5 extends it to its full 8 MB as the last act of making it.
        // A limit that stopped HDF5's own writes would leave a file HDF5 1.10 cannot close, and its
        // termination would crash this process at exit (that case is tested through `surge run`,
        // invalid_input_test.cpp). On a loaded machine the file's thread may still be making it:
        // the run waits here for it (at most 60 s), which the file's thread does not depend on.
        std::error_code ignored;
        for (int wait = 0; wait < 60000 && fs::file_size(partial, ignored) < 4'000'000; ++wait) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        rlimit limit = unlimited;
        limit.rlim_cur = 256 * 1024;  // the file's series lie beyond
        setrlimit(RLIMIT_FSIZE, &limit);
        limited = true;
      });
      outputs.commit();
    } catch (const OutputError& error) {
      message = error.what();
    }
    setrlimit(RLIMIT_FSIZE, &unlimited);
    EXPECT_NE(message.find("results.h5"), std::string::npos) << message;
    EXPECT_NE(message.find(std::strerror(EFBIG)), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(directory)) << "the run created the directory, and removes it";
  }
  std::signal(SIGXFSZ, previousHandler);
  fs::remove_all(directory);
}

// A results.h5 that cannot be created (its temporary name is taken by a directory) is an
// OutputError before the first step, whether the datasets are then made before the run or
// alongside it, on one thread or on every hardware thread, and nothing of the run is left behind.
TEST(StreamedResults, AFileThatCannotBeCreatedIsAnOutputErrorAndLeavesNothing) {
  const unsigned hardwareThreads = std::max(1u, std::thread::hardware_concurrency());
  const fs::path directory = scratchDirectory("uncreatable");
  for (const FileWork work : {FileWork::alongside, FileWork::onRunThread}) {
    for (int threads : {1, static_cast<int>(hardwareThreads)}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, " + (work == FileWork::alongside ? "alongside" : "on the run's thread"));
      Simulation simulation(gridOf(0.2));
      simulation.setThreads(threads);
      fs::create_directories(directory / ".results.h5.partial");
      try {
        StreamedRunOutputs outputs(simulation, directory.string(), work);
        ADD_FAILURE() << "no error before the run";
      } catch (const OutputError& error) {
        EXPECT_NE(std::string(error.what()).find("results.h5"), std::string::npos) << error.what();
      }
      EXPECT_FALSE(fs::exists(directory / "results.h5"));
      EXPECT_FALSE(fs::exists(directory / "summary.json"));
      EXPECT_FALSE(fs::exists(directory / ".summary.json.partial"));
    }
  }
  fs::remove_all(directory);
}

// summary.json's stage_wall_seconds: every stage of the run once, in the order a run goes through
// them whatever the order they were noted in, the stepping being the loop's wall_seconds.
TEST(StreamedResults, SummaryTimesEveryStageInRunOrder) {
  const fs::path directory = scratchDirectory("stages");
  Simulation simulation(referenceRigWithProfile(0.02));
  simulation.noteStageSeconds("load", 0.25);
  {
    StreamedRunOutputs outputs(simulation, directory.string());
    simulation.run();
    outputs.commit();
  }
  std::ifstream file(directory / "summary.json");
  const nlohmann::ordered_json summary = nlohmann::ordered_json::parse(file);
  const nlohmann::ordered_json& stages = summary.at("stage_wall_seconds");
  std::vector<std::string> names;
  for (const auto& [name, seconds] : stages.items()) {
    names.push_back(name);
    EXPECT_GE(seconds.get<double>(), 0.0) << name;
  }
  const std::vector<std::string> expected{"load", "time_step_plan", "steady_state", "segments_and_nodes",
                                          "results_file_attach", "results_file_create", "results_file_wait", "stepping", "results_file_finish"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(stages.at("load").get<double>(), 0.25);
  EXPECT_EQ(stages.at("stepping").get<double>(), summary.at("wall_seconds").get<double>());
  EXPECT_EQ(summary.at("units").at("stage_wall_seconds").get<std::string>().rfind("s,", 0), 0U);
  fs::remove_all(directory);
}

TEST(StreamedResults, RecorderBuffersDoNotGrowWithTheNumberOfSteps) {
  // Two runs of the same network with full histories, one four times longer: the same buffer
  // bytes before and after, the same blocks' size, and every row handed on. Both record more rows
  // than one block (a run shorter than a block gets a smaller one), so the bytes must be equal.
  std::size_t bytes[2] = {0, 0};
  const double durations[2] = {0.1, 0.4};
  for (int run = 0; run < 2; ++run) {
    NetworkDefinition network = referenceRigWithProfile(durations[run]);
    RunOverrides overrides;
    overrides.recordAll = true;
    applyOverrides(network, overrides);
    Simulation simulation(network);
    CountingSink sink;
    simulation.streamRecordingTo(sink);
    const std::size_t before = simulation.recordingBufferBytes();
    simulation.run();
    EXPECT_EQ(simulation.recordingBufferBytes(), before);
    const long steps = simulation.plan().steps;
    EXPECT_EQ(sink.sampleRows, expectedSamples(steps, simulation.recording().sampleStride));
    EXPECT_EQ(sink.profileRows[0], static_cast<std::size_t>(steps + 1));
    EXPECT_LE(sink.largestSampleBlock, simulation.recording().sampleRowsPerBlock);
    EXPECT_DOUBLE_EQ(sink.lastTimes.back(), simulation.time());
    EXPECT_TRUE(simulation.recording().time.empty());
    bytes[run] = before;
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  // Bounded by the block length: 1024 rows of 9 series and one profile block (head, flow, time)
  // of ~1 MiB per dataset; the run of 0.4 s alone would need 25001 × 762 × 16 B ≈ 305 MB.
  EXPECT_LT(bytes[1], std::size_t{4} << 20);
}

// `surge run --sampling-interval`: the series' stride replaced, rounded to whole steps; below Δt,
// every step.
TEST(StreamedResults, SamplingIntervalOverrideSetsTheSeriesStride) {
  for (const auto& [interval, stride] : {std::pair{1e-9, 1L}, std::pair{1.6e-4, 10L}}) {
    NetworkDefinition network = referenceRigWithProfile(0.01);
    RunOverrides overrides;
    overrides.samplingInterval = interval;
    applyOverrides(network, overrides);
    Simulation simulation(network);
    ASSERT_DOUBLE_EQ(simulation.plan().dt, 1.6e-5);
    EXPECT_EQ(simulation.recording().sampleStride, stride);
    simulation.run();
    EXPECT_EQ(simulation.recording().time.size(), expectedSamples(simulation.plan().steps, stride)) << interval;
  }
}

// Rows the in-memory recording took (the initial state, read before streaming began) go back into
// the recorder's staged rows and blocks, so the streamed series still have every row in order, here
// with a sample at every step (rows staged in groups of eight, blocks not a multiple of eight).
TEST(StreamedResults, RowsReadBeforeStreamingAreStreamedInOrder) {
  NetworkDefinition network = referenceRigWithProfile(0.003);  // 188 steps
  RunOverrides overrides;
  overrides.samplingInterval = 1e-9;
  applyOverrides(network, overrides);
  Simulation inMemory(network), streamed(network);
  inMemory.run();
  ASSERT_EQ(streamed.recording().time.size(), 1u);  // reads the initial row into memory
  CountingSink sink;
  streamed.streamRecordingTo(sink);
  streamed.run();
  (void)streamed.recording();
  ASSERT_EQ(sink.sampleRows, inMemory.recording().time.size());
  EXPECT_EQ(sink.times, inMemory.recording().time);
  ASSERT_EQ(inMemory.nodeIndex("valve"), 1);
  EXPECT_EQ(sink.secondNodeHeads, inMemory.recording().nodeHead[1]);
  // The pipe's end series too: its heads are stored as its nodes' (recorder.hpp), its flows alone.
  const Recording::PipeEnds& ends = inMemory.recording().pipeEnds[0];
  EXPECT_EQ(sink.firstPipeEnds[SampleBlock::flowStart], ends.flowStart);
  EXPECT_EQ(sink.firstPipeEnds[SampleBlock::flowEnd], ends.flowEnd);
  EXPECT_EQ(sink.firstPipeEnds[SampleBlock::headStart], ends.headStart);
  EXPECT_EQ(sink.firstPipeEnds[SampleBlock::headEnd], ends.headEnd);
  EXPECT_EQ(ends.headEnd, inMemory.recording().nodeHead[1]);
  ASSERT_EQ(inMemory.recording().probes.size(), 1u);
  EXPECT_EQ(sink.firstProbe[SampleBlock::probeHead], inMemory.recording().probes[0].head);
  EXPECT_EQ(sink.firstProbe[SampleBlock::probeFlow], inMemory.recording().probes[0].flow);
}

// An envelope is the extreme over every step, not over the samples: against the full history of the
// same run, exactly, at every point, through a closure and the reflections after it. Both solvers
// keep it inside their steps (moc_segment.hpp, sph_segment.hpp: two levels every other step, the
// interior inside the kernel), so every path that does is run: MOC; SPH with each integrator (the
// last continuity stage folds in the old level and the new one), with a stencil wider than the
// default (no fused loop: the segment folds all particles after the step), and stepping in
// stretches (Vardy–Brown friction on 304 reaches, longer than one stretch of 256). Read after an odd and an even number of steps
// and at the end (reading settles the level a step left out). (Whether an SPH pipe of 304 reaches
// with a convolution takes the stretches is sph_stretches_test.cpp's to check.) In stretches the
// sweep's direction and the fold both alternate step by step, so an unread run would fold on the
// backward sweeps only. A read that settles a level moves the folds to the other sweeps: here the
// steps up to 101 fold on backward sweeps and those after it on forward ones, and both are checked.

struct EnvelopeCase {
  std::string name;
  SolverKind solver;
  double dx;
  std::optional<FrictionModel> friction;
  SphSettings sph;
  double duration = 0.35;  // s: through the closure (0.269–0.303 s)
};

std::vector<EnvelopeCase> envelopeCases() {
  SphSettings forward, rk3, wide;
  forward.integrator = SphIntegrator::forward_euler;
  forward.force = true;  // unstable at Courant 1: its run ends at 0.02 s, before it grows large
  rk3.integrator = SphIntegrator::ssp_rk3;
  wide.smoothingRatio = 1.8;  // support 3.6 Δx: a half-width of 3, not the default 2
  return {{"moc", SolverKind::moc, 0.1, std::nullopt, {}},
          {"sph symplectic Euler", SolverKind::sph, 0.1, std::nullopt, {}},
          {"sph forward Euler", SolverKind::sph, 0.1, std::nullopt, forward, 0.02},
          {"sph SSP-RK3", SolverKind::sph, 0.1, std::nullopt, rk3},
          {"sph wide stencil", SolverKind::sph, 0.1, std::nullopt, wide},
          {"sph in stretches", SolverKind::sph, 0.05, FrictionModel::vardy_brown, {}}};
}

TEST(StreamedResults, EnvelopesAreTheExtremesOfEveryStep) {
  for (const EnvelopeCase& c : envelopeCases()) {
    NetworkDefinition network = referenceRigWithProfile(c.duration);
    RunOverrides overrides;
    overrides.recordAll = true;
    overrides.solver = c.solver;
    overrides.dx = c.dx;  // 0.1 m: 152 reaches, a full history of 4 400 rows, 11 MB
    overrides.friction = c.friction;
    applyOverrides(network, overrides);
    network.defaultSph = c.sph;
    Simulation simulation(network);
    const long steps = simulation.plan().steps;
    for (const long readAt : {1L, 2L, 101L, steps - 1, steps}) {
      SCOPED_TRACE(c.name + ", after step " + std::to_string(readAt));
      if (readAt == steps) {
        simulation.run();
      } else {
        while (simulation.stepsTaken() < readAt) simulation.step();
      }
      const Recording& recording = simulation.recording();
      ASSERT_EQ(recording.envelopes.size(), 1u);
      const Recording::Envelope& envelope = recording.envelopes[0];
      const Recording::Profile& profile = recording.profiles[0];
      const std::size_t points = profile.position.size(), rows = profile.time.size();
      ASSERT_EQ(rows, static_cast<std::size_t>(readAt + 1));
      ASSERT_EQ(envelope.headMax.size(), points);
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < points; ++i) {
        double highest = -INFINITY, lowest = INFINITY;
        for (std::size_t row = 0; row < rows; ++row) {
          highest = std::max(highest, profile.head[row * points + i]);
          lowest = std::min(lowest, profile.head[row * points + i]);
        }
        if (envelope.headMax[i] != highest || envelope.headMin[i] != lowest) {
          if (++wrong <= 3) ADD_FAILURE() << "point " << i << ": " << envelope.headMax[i] << " / " << envelope.headMin[i]
                                          << " against " << highest << " / " << lowest;
        }
      }
      EXPECT_EQ(wrong, 0u);
      if (readAt == steps && c.duration > 0.303) {
        EXPECT_GT(envelope.headMax[points - 1], envelope.headMax[0] + 10.0);  // the closure's surge reached the valve end
      }
    }
  }
}

TEST(StreamedResults, StreamingMustStartBeforeTheFirstStep) {
  Simulation simulation(referenceRigWithProfile(0.01));
  simulation.step();
  CountingSink sink;
  EXPECT_THROW(simulation.streamRecordingTo(sink), std::logic_error);
}

TEST(StreamedResults, EveryPipeProfiledWithPipesAll) {
  // The shipped tee, its profile list replaced by `all`.
  std::ifstream file(testing::sourcePath("networks/tee_with_dead_end.yaml"));
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string listed = "profiles: {pipes: [branch], interval: 0.1}";
  ASSERT_NE(text.find(listed), std::string::npos);
  text.replace(text.find(listed), listed.size(), "profiles: {pipes: all, interval: 0.1}");
  const NetworkDefinition network = loadNetworkText(text, "tee_with_dead_end.yaml");
  EXPECT_TRUE(network.outputs.profileEveryPipe);
  Simulation simulation(network);
  simulation.run();
  const Recording& recording = simulation.recording();
  ASSERT_EQ(recording.profiles.size(), network.pipes.size());
  const std::size_t rows = expectedSamples(simulation.plan().steps, recording.profiles.front().stride);
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    EXPECT_EQ(recording.profiles[p].pipe, static_cast<int>(p));
    EXPECT_EQ(recording.profiles[p].time.size(), rows);
    EXPECT_EQ(recording.profiles[p].head.size(), rows * recording.profiles[p].position.size());
  }
}

}  // namespace
}  // namespace surge
