// The output files of a run under temporary names, renamed only when complete (docs/cli.md, "Output
// files"): from an in-memory recording after the run, or streamed while it runs.
#include "surge/results_writer.hpp"

#include <H5Cpp.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <exception>
#include <fstream>
#include <system_error>

#include "io/file_thread.hpp"
#include "io/results_file.hpp"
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
      ResultsFile file(simulation, recording, paths.resultsTemporary.string(), recording.time.size(),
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

// Copies of blocks on their way to the file's thread may hold this much memory before the run's
// thread waits for that thread's writes; a larger block is written on the run's thread (its copy
// would double the largest buffer of a large network, for a write that is short beside the steps
// that fill such a block).
constexpr std::size_t kQueuedCopiesLimitBytes = std::size_t{64} << 20;

struct StreamedRunOutputs::State {
  Simulation& simulation;
  fs::path directory;
  OutputPaths paths;
  fs::path createdDirectory{};
  std::unique_ptr<ResultsFile> file{};
  double creationSeconds = 0.0;  // written by whichever thread creates the file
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

StreamedRunOutputs::StreamedRunOutputs(Simulation& simulation, const std::string& directory, FileWork work)
    : state_(new State{simulation, fs::path(directory), OutputPaths(fs::path(directory))}) {
  try {
    reportingOutputErrors(state_->paths, [&] {
      state_->createdDirectory = createDirectories(state_->directory);
      // The temporary file is created here, empty, whoever fills it: an unwritable directory (or a
      // directory of that name) is an error before the first step on either path below.
      checkWritable(state_->paths);
      // Streaming first, so that reading the layout below hands no rows to memory on the way.
      simulation.streamRecordingTo(*this);
      const Recording& recording = simulation.recording();
      // HDF5 (a thread-safe build) keeps its error printing per thread: off on this one too, which
      // finishes the file.
      H5::Exception::dontPrint();
      State& state = *state_;
      auto create = [&state, &simulation, &recording] {
        Stopwatch creating;
        state.file = std::make_unique<ResultsFile>(simulation, recording, state.paths.resultsTemporary.string(),
                                                   recording.plannedSamples, recording.plannedProfileRows);
        state.creationSeconds = creating.seconds();
      };
      // Creating results.h5 is serial HDF5 work, one object at a time (1.1 s for the 46 000 series
      // of a 10 226-pipe network, longer than 10 s of its stepping at dx = 10 m on one thread), and
      // each block written is system calls and the kernel's page-cache work (10 % of the reference
      // rig's stepping when it is sampled at every step). Both are done on a thread of their own
      // while the run steps. Also when every hardware thread steps: that thread then shares the
      // cores with the stepping, which it slows, but the total is shorter than doing the file's
      // work first (the 10 226-pipe grid, 10 s, two threads on two cores: medians 2.66 against
      // 3.06 s at dx = 10 m, 5.69–6.10 against 6.09–6.97 s at dx = 2.5 m; docs/performance.md
      // §Threads).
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
        simulation.noteStageSeconds("results_file_create", state.creationSeconds);
        simulation.noteStageSeconds("results_file_wait", 0.0);
      }
    });
  } catch (...) {
    state_->discard();
    throw;
  }
}

StreamedRunOutputs::~StreamedRunOutputs() {
  if (!state_->committed) state_->discard();
}

// A block handed on is valid only during the call (recording_sink.hpp): for the file's thread it is
// copied, its series packed (rowCapacity = rows, a column each), into memory the task owns.
void StreamedRunOutputs::appendSamples(const SampleBlock& block) {
  reportingOutputErrors(state_->paths, [&] {
    State& state = *state_;
    const std::size_t series = SampleBlock::seriesCount(block.nodes, block.pipes, block.probes, block.inlineValves);
    const std::size_t doubles = series * block.rows;
    if (!state.copies(doubles * sizeof(double))) {
      state.fileWithEveryBlock().appendSamples(block);
      return;
    }
    std::shared_ptr<double[]> values(new double[doubles]);
    for (std::size_t s = 0; s < series; ++s) {
      std::memcpy(values.get() + s * block.rows, block.series(s), block.rows * sizeof(double));
    }
    SampleBlock copy = block;
    copy.rowCapacity = block.rows;
    copy.values = values.get();
    copy.columns = nullptr;  // every series packed in its own column
    state.fileThread->submit([&state, copy, values] { state.file->appendSamples(copy); }, doubles * sizeof(double));
  });
}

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
  if (state_->simulation.stepsTaken() != state_->simulation.plan().steps) {
    throw std::logic_error("StreamedRunOutputs::commit: the run has not taken exactly its planned steps");
  }
  reportingOutputErrors(state_->paths, [&] {
    State& state = *state_;
    ResultsFile& file = state.fileWithEveryBlock();  // the file made, and the stepping's blocks written
    if (state.fileThread) {
      state.simulation.noteStageSeconds("results_file_create", state.creationSeconds);
      state.simulation.noteStageSeconds("results_file_wait", state.fileThread->waitedSeconds());
      state.fileThread.reset();  // idle now: the rest is written here
    }
    Stopwatch stopwatch;
    file.finish(state.simulation.recording());  // recording() hands the last block on first
    state.file.reset();
    state.simulation.noteStageSeconds("results_file_finish", stopwatch.seconds());
    writeSummaryAndRename(state.simulation, state.paths);
  });
  state_->committed = true;
}

}  // namespace surge
