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
#include <future>
#include <system_error>
#include <thread>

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

struct StreamedRunOutputs::State {
  Simulation& simulation;
  fs::path directory;
  OutputPaths paths;
  fs::path createdDirectory{};
  std::unique_ptr<ResultsFile> file{};
  // results.h5 while it is being created on a thread of its own (the constructor says when), and
  // how long that took, written by that thread before it finishes.
  std::future<std::unique_ptr<ResultsFile>> creation{};
  double creationSeconds = 0.0;
  std::exception_ptr creationFailure{};  // kept, so that every later use reports it again
  bool committed = false;

  // The file, waiting for its creation the first time it is needed (a block handed on, or the
  // commit); an error of the creation surfaces here, and again at every later call. Called on the
  // thread that runs the simulation.
  ResultsFile& createdFile() {
    if (creation.valid()) {
      Stopwatch waiting;
      try {
        file = creation.get();
      } catch (...) {
        creationFailure = std::current_exception();
      }
      simulation.noteStageSeconds("results_file_create", creationSeconds);
      simulation.noteStageSeconds("results_file_wait", waiting.seconds());
    }
    if (creationFailure) std::rethrow_exception(creationFailure);
    return *file;
  }

  void discard() {
    // The creating thread must be done (and its file closed) before the file is removed.
    try {
      if (creation.valid()) createdFile();
    } catch (...) {  // the run already failed, or failed to start: that error is the one reported
    }
    file.reset();  // closes the HDF5 file before it is removed
    paths.removeTemporaries();
    removeCreatedDirectories(directory, createdDirectory);
  }
};

StreamedRunOutputs::StreamedRunOutputs(Simulation& simulation, const std::string& directory)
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
        auto file = std::make_unique<ResultsFile>(simulation, recording, state.paths.resultsTemporary.string(),
                                                  recording.plannedSamples, recording.plannedProfileRows);
        state.creationSeconds = creating.seconds();
        return file;
      };
      // Creating results.h5 is serial HDF5 work, one object at a time (1.1 s for the 46 000 series
      // of a 10 226-pipe network, longer than 10 s of its stepping at dx = 10 m on one thread). When the run
      // leaves a hardware thread idle, the file is created on it while the run steps; the first
      // block handed on, or the commit, waits for it. Otherwise (every core steps) it is created
      // here, before the run, as a thread of its own would only take a core from the stepping.
      const unsigned hardwareThreads = std::thread::hardware_concurrency();
      if (static_cast<unsigned>(simulation.threads()) < hardwareThreads) {
        try {
          state.creation = std::async(std::launch::async, create);
        } catch (const std::system_error&) {  // no thread to be had: create it here, as below
        }
      }
      if (!state.creation.valid()) {
        state.file = create();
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

void StreamedRunOutputs::appendSamples(const SampleBlock& block) {
  reportingOutputErrors(state_->paths, [&] { state_->createdFile().appendSamples(block); });
}

void StreamedRunOutputs::appendProfile(const ProfileBlock& block) {
  reportingOutputErrors(state_->paths, [&] { state_->createdFile().appendProfile(block); });
}

void StreamedRunOutputs::commit() {
  // The recorder hands its last block on when the last planned step is taken.
  if (state_->simulation.stepsTaken() != state_->simulation.plan().steps) {
    throw std::logic_error("StreamedRunOutputs::commit: the run has not taken exactly its planned steps");
  }
  reportingOutputErrors(state_->paths, [&] {
    ResultsFile& file = state_->createdFile();
    Stopwatch stopwatch;
    file.finish(state_->simulation.recording());
    state_->file.reset();
    state_->simulation.noteStageSeconds("results_file_finish", stopwatch.seconds());
    writeSummaryAndRename(state_->simulation, state_->paths);
  });
  state_->committed = true;
}

}  // namespace surge
