// The output files of a run under temporary names, renamed only when complete (docs/cli.md, "Output
// files"): from an in-memory recording after the run, or streamed while it runs.
#include "surge/results_writer.hpp"

#include <H5Cpp.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <system_error>

#include "io/file_thread.hpp"
#include "io/results_file.hpp"
#include "io/storage_exchange.hpp"
#include "simulation/recorder.hpp"
#include "util/stopwatch.hpp"

namespace surge {
namespace {

namespace fs = std::filesystem;

struct OutputPaths {
  fs::path results, summary, resultsTemporary, summaryTemporary;
  explicit OutputPaths(const fs::path& directory)
      : results(directory / "results.h5"),
        summary(directory / "summary.json"),
        resultsTemporary(directory / ".results.h5.partial"),
        summaryTemporary(directory / ".summary.json.partial") {}
  void removeTemporaries() const {
    std::error_code ignored;
    fs::remove(resultsTemporary, ignored);
    fs::remove(summaryTemporary, ignored);
  }
};

// Runs `write`, turning HDF5 and file-system errors into OutputError naming the results file.
template <class Write>
void reportingOutputErrors(const OutputPaths& paths, Write&& write) {
  try {
    write();
  } catch (const H5::Exception& error) {
    throw OutputError("cannot write " + paths.results.string() + ": " + error.getDetailMsg());
  } catch (const fs::filesystem_error& error) {
    throw OutputError(error.what());  // "filesystem error: ..." already
  }
}

void writeSummaryAndRename(const Simulation& simulation, const OutputPaths& paths) {
  std::ofstream out(paths.summaryTemporary);
  out << summaryJson(simulation) << '\n';
  out.close();
  if (!out) throw OutputError("cannot write " + paths.summaryTemporary.string());
  fs::rename(paths.resultsTemporary, paths.results);
  fs::rename(paths.summaryTemporary, paths.summary);
}

// Creates `directory` with its parents; returns the outermost directory it created (empty when it
// existed), so that a failed run can remove what it made.
fs::path createDirectories(const fs::path& directory) {
  fs::path outermostCreated;
  for (fs::path path = fs::absolute(directory); !fs::exists(path); path = path.parent_path()) outermostCreated = path;
  fs::create_directories(directory);
  return outermostCreated;
}

// Removes `directory` and its parents up to `outermostCreated`, each only when empty.
void removeCreatedDirectories(const fs::path& directory, const fs::path& outermostCreated) {
  if (outermostCreated.empty()) return;
  std::error_code ignored;
  for (fs::path path = fs::absolute(directory);; path = path.parent_path()) {
    fs::remove(path, ignored);
    if (path == outermostCreated || path == path.parent_path()) break;
  }
}

// Creates (truncates) the temporary results file, empty, and closes it: whether the directory
// takes the file, known before a step is taken. Throws OutputError naming results.h5.
void checkWritable(const OutputPaths& paths) {
  const int descriptor = ::open(paths.resultsTemporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) throw OutputError("cannot write " + paths.results.string() + ": " + std::strerror(errno));
  ::close(descriptor);
}

}  // namespace

void writeRunOutputs(const Simulation& simulation, const std::string& directory) {
  const OutputPaths paths{fs::path(directory)};
  try {
    reportingOutputErrors(paths, [&] {
      fs::create_directories(directory);
      const Recording& recording = simulation.recording();
      ResultsFile file(simulation.network(), simulation.plan().dt, recording, paths.resultsTemporary.string(), recording.time.size(),
                       recording.profiles.empty() ? 0 : recording.profiles.front().time.size());
      replayRecording(recording, file);
      file.finish(recording);
      writeSummaryAndRename(simulation, paths);
    });
  } catch (...) {
    paths.removeTemporaries();
    throw;
  }
}

// Copies of profile blocks on their way to the file's thread (the recorder's sample blocks go with
// their own storage, takeSamples) may hold this much memory before the run's thread waits for that
// thread's writes; a larger block is written on the run's thread (its copy would double the largest
// buffer of a large network, for a write that is short beside the steps that fill such a block).
constexpr std::size_t kQueuedCopiesLimitBytes = std::size_t{64} << 20;

struct StreamedRunOutputs::State {
  // What the file is made from: the network (a copy when the outputs start before the simulation
  // exists, which takes its network by value; else the simulation's), its Δt and what the run will
  // record (recordingLayout). The simulation, from attach() on.
  std::shared_ptr<const NetworkDefinition> network;
  double timeStep = 0.0;
  long plannedSteps = 0;
  Recording layout;
  Simulation* simulation = nullptr;
  fs::path directory;
  OutputPaths paths;
  fs::path createdDirectory{};
  std::unique_ptr<ResultsFile> file{};
  double creationSeconds = 0.0;  // written by whichever thread creates the file
  // Which storage of the recorder's blocks of series the run fills next (takeSamples). Declared
  // before the thread, whose tasks hand their storages back to it, also when they are dropped unrun.
  StorageExchange storages{};
  // The thread that creates the file and writes its blocks (FileWork::alongside); declared
  // after `file`, which its tasks use, so that it is stopped first.
  std::unique_ptr<FileThread> fileThread{};
  bool committed = false;

  // The file once every task of the file's thread has run; a failure of that thread surfaces here,
  // and again at every later call. Called on the thread that runs the simulation.
  ResultsFile& fileWithEveryBlock() {
    if (fileThread) fileThread->finish();
    return *file;
  }

  // Whether `bytes` of block go to the file's thread (as a copy) rather than being written here.
  bool copies(std::size_t bytes) const { return fileThread && bytes <= kQueuedCopiesLimitBytes; }

  void discard() {
    // The file's thread must be done (and the file closed) before the file is removed: the task
    // running is waited for, the others dropped.
    fileThread.reset();
    file.reset();  // closes the HDF5 file before it is removed
    paths.removeTemporaries();
    removeCreatedDirectories(directory, createdDirectory);
  }
};

StreamedRunOutputs::StreamedRunOutputs(const NetworkDefinition& network, const std::string& directory, FileWork work)
    : state_(new State{std::make_shared<const NetworkDefinition>(network), 0.0, 0, {}, nullptr, fs::path(directory),
                       OutputPaths(fs::path(directory))}) {
  // The plan first: a network it rejects (InputError) leaves the disk untouched.
  start(planTimeSteps(network), work);
}

StreamedRunOutputs::StreamedRunOutputs(Simulation& simulation, const std::string& directory, FileWork work)
    // The simulation's own network (it outlives the outputs), not a copy.
    : state_(new State{std::shared_ptr<const NetworkDefinition>(std::shared_ptr<const NetworkDefinition>(), &simulation.network()),
                       0.0, 0, {}, nullptr, fs::path(directory), OutputPaths(fs::path(directory))}) {
  start(simulation.plan(), work);
  attach(simulation);
}

void StreamedRunOutputs::start(const TimeStepPlan& plan, FileWork work) {
  State& state = *state_;
  state.timeStep = plan.dt;
  state.plannedSteps = plan.steps;
  state.layout = recordingLayout(*state.network, plan);
  try {
    reportingOutputErrors(state.paths, [&] {
      state.createdDirectory = createDirectories(state.directory);
      // The temporary file is created here, empty, whoever fills it: an unwritable directory (or a
      // directory of that name) is an error before the first step on either path below.
      checkWritable(state.paths);
      // HDF5 (a thread-safe build) keeps its error printing per thread: off on this one too, which
      // finishes the file.
      H5::Exception::dontPrint();
      auto create = [&state] {
        Stopwatch creating;
        state.file = std::make_unique<ResultsFile>(*state.network, state.timeStep, state.layout,
                                                   state.paths.resultsTemporary.string(), state.layout.plannedSamples,
                                                   state.layout.plannedProfileRows);
        state.creationSeconds = creating.seconds();
      };
      // Creating results.h5 is serial HDF5 work, one object at a time (1.1 s for the 46 000 series
      // of a 10 226-pipe network, longer than 10 s of its stepping at dx = 10 m on one thread), and
      // each block written is system calls and the kernel's page-cache work (10 % of the reference
      // rig's stepping when it is sampled at every step). Both are done on a thread of their own
      // while the run is set up and steps. Also when every hardware thread steps: that thread then
      // shares the cores with the stepping, which it slows, but the total is shorter than doing the
      // file's work first (the 10 226-pipe grid, 10 s, two threads on two cores: medians 2.66
      // against 3.06 s at dx = 10 m, 5.69–6.10 against 6.09–6.97 s at dx = 2.5 m;
      // docs/performance.md §Threads).
      if (work == FileWork::alongside) {
        try {
          state.fileThread = std::make_unique<FileThread>(kQueuedCopiesLimitBytes);
        } catch (const std::system_error&) {  // no thread to be had: everything on this one, as below
        }
      }
      if (state.fileThread) {
        state.fileThread->submit(create, 0);
      } else {
        create();
      }
    });
  } catch (...) {
    state_->discard();
    throw;
  }
}

namespace {

// Whether `a` and `b` record the same series in the same places, blocks and files: what results.h5
// was made from (names, ends and kinds of nodes and pipes; probes, profiles, envelopes, inline
// valves; strides, rows per block and planned rows).
bool sameRecordedLayout(const NetworkDefinition& networkA, const Recording& a, const NetworkDefinition& networkB,
                        const Recording& b) {
  if (networkA.nodes.size() != networkB.nodes.size() || networkA.pipes.size() != networkB.pipes.size()) return false;
  for (std::size_t n = 0; n < networkA.nodes.size(); ++n) {
    if (networkA.nodes[n].name != networkB.nodes[n].name || networkA.nodes[n].kind != networkB.nodes[n].kind) return false;
  }
  for (std::size_t p = 0; p < networkA.pipes.size(); ++p) {
    const PipeDefinition &x = networkA.pipes[p], &y = networkB.pipes[p];
    if (x.name != y.name || x.startNode != y.startNode || x.endNode != y.endNode) return false;
  }
  if (a.sampleStride != b.sampleStride || a.sampleRowsPerBlock != b.sampleRowsPerBlock ||
      a.profileRowsPerBlock != b.profileRowsPerBlock || a.plannedSamples != b.plannedSamples ||
      a.plannedProfileRows != b.plannedProfileRows || a.probes.size() != b.probes.size() ||
      a.profiles.size() != b.profiles.size() || a.envelopes.size() != b.envelopes.size() ||
      a.inlineValves.size() != b.inlineValves.size()) {
    return false;
  }
  for (std::size_t k = 0; k < a.probes.size(); ++k) {
    const Recording::Probe &x = a.probes[k], &y = b.probes[k];
    if (x.name != y.name || x.pipe != y.pipe || x.point != y.point || x.position != y.position) return false;
  }
  for (std::size_t k = 0; k < a.profiles.size(); ++k) {
    const Recording::Profile &x = a.profiles[k], &y = b.profiles[k];
    if (x.pipe != y.pipe || x.stride != y.stride || x.position != y.position) return false;
  }
  for (std::size_t k = 0; k < a.envelopes.size(); ++k) {
    if (a.envelopes[k].pipe != b.envelopes[k].pipe || a.envelopes[k].position != b.envelopes[k].position) return false;
  }
  for (std::size_t k = 0; k < a.inlineValves.size(); ++k) {
    const Recording::InlineValve &x = a.inlineValves[k], &y = b.inlineValves[k];
    if (x.node != y.node || x.upstreamPipe != y.upstreamPipe || x.downstreamPipe != y.downstreamPipe ||
        x.upstreamEndsAtValve != y.upstreamEndsAtValve || x.downstreamEndsAtValve != y.downstreamEndsAtValve) {
      return false;
    }
  }
  return true;
}

}  // namespace

void StreamedRunOutputs::attach(Simulation& simulation) {
  State& state = *state_;
  if (state.simulation) throw std::logic_error("StreamedRunOutputs::attach: a simulation is attached already");
  // Every check before the simulation streams here: a refused simulation keeps its own recording.
  if (simulation.plan().steps != state.plannedSteps || simulation.plan().dt != state.timeStep ||
      !sameRecordedLayout(simulation.network(), recordingLayout(simulation.network(), simulation.plan()), *state.network,
                          state.layout)) {
    throw std::logic_error("StreamedRunOutputs::attach: the simulation is not of the network the outputs were started for");
  }
  try {
    Stopwatch attaching;  // the recorder's second block of series, for a run longer than one block
    simulation.streamRecordingTo(*this);
    simulation.noteStageSeconds("results_file_attach", attaching.seconds());
  } catch (...) {
    state_->discard();
    throw;
  }
  state.simulation = &simulation;
}

StreamedRunOutputs::~StreamedRunOutputs() {
  if (!state_->committed) state_->discard();
}

// A block handed on here is valid only during the call (recording_sink.hpp), so it is written
// before the call returns, once the file's thread (if any) has done its work. The recorder's own
// blocks come by takeSamples, written on that thread from their own storage; this is the run's
// thread's path when there is no file thread, and the path of other callers (replayRecording).
void StreamedRunOutputs::appendSamples(const SampleBlock& block) {
  reportingOutputErrors(state_->paths, [&] { state_->fileWithEveryBlock().appendSamples(block); });
}

std::shared_ptr<SampleStorage> StreamedRunOutputs::takeSamples(const SampleBlock& block, std::shared_ptr<SampleStorage> storage) {
  State& state = *state_;
  if (!state.fileThread) {
    appendSamples(block);
    return storage;
  }
  // Written from the recorder's own storage: no copy. When the task cannot be queued, the storage
  // stays the recorder's, with its rows.
  std::shared_ptr<SampleStorage> next;
  reportingOutputErrors(state.paths, [&] {
    next = state.storages.exchange(*state.fileThread, std::move(storage), [&state, block] { state.file->appendSamples(block); });
  });
  return next;
}

bool StreamedRunOutputs::keepsSampleBlocks() const { return state_->fileThread != nullptr; }

void StreamedRunOutputs::appendProfile(const ProfileBlock& block) {
  reportingOutputErrors(state_->paths, [&] {
    State& state = *state_;
    const std::size_t field = block.rows * block.points;  // doubles of the head, and of the flow
    const std::size_t doubles = block.rows + 2 * field;
    if (!state.copies(doubles * sizeof(double))) {
      state.fileWithEveryBlock().appendProfile(block);
      return;
    }
    std::shared_ptr<double[]> values(new double[doubles]);
    std::memcpy(values.get(), block.time, block.rows * sizeof(double));
    std::memcpy(values.get() + block.rows, block.head, field * sizeof(double));
    std::memcpy(values.get() + block.rows + field, block.flow, field * sizeof(double));
    ProfileBlock copy = block;
    copy.time = values.get();
    copy.head = copy.time + block.rows;
    copy.flow = copy.head + field;
    state.fileThread->submit([&state, copy, values] { state.file->appendProfile(copy); }, doubles * sizeof(double));
  });
}

void StreamedRunOutputs::commit() {
  // The recorder hands its last block on when the last planned step is taken.
  if (!state_->simulation) throw std::logic_error("StreamedRunOutputs::commit: no simulation was attached");
  if (state_->simulation->stepsTaken() != state_->simulation->plan().steps) {
    throw std::logic_error("StreamedRunOutputs::commit: the run has not taken exactly its planned steps");
  }
  reportingOutputErrors(state_->paths, [&] {
    State& state = *state_;
    ResultsFile& file = state.fileWithEveryBlock();  // the file made, and the stepping's blocks written
    Simulation& simulation = *state.simulation;
    simulation.noteStageSeconds("results_file_create", state.creationSeconds);
    simulation.noteStageSeconds("results_file_wait",
                                (state.fileThread ? state.fileThread->waitedSeconds() : 0.0) + state.storages.waitedSeconds());
    state.fileThread.reset();  // idle now (if there was one): the rest is written here
    state.storages.release();  // a block of series the recorder no longer needs (up to 128 MiB)
    Stopwatch stopwatch;
    file.finish(simulation.recording());  // recording() hands the last block on first
    state.file.reset();
    simulation.noteStageSeconds("results_file_finish", stopwatch.seconds());
    writeSummaryAndRename(simulation, state.paths);
  });
  state_->committed = true;
}

}  // namespace surge
