// Output files of a run: results.h5 (HDF5, readable by h5py and h5dump) and summary.json.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "surge/recording_sink.hpp"
#include "surge/simulation.hpp"

namespace surge {

// An output file that cannot be written (HDF5 or JSON write, directory creation).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes DIR/results.h5 and DIR/summary.json from an in-memory run (the library's default mode).
// Both are written under temporary names and renamed only when complete, so a failure leaves no
// partial file. Creates DIR when missing. Throws OutputError.
void writeRunOutputs(const Simulation& simulation, const std::string& directory);

// Streams DIR/results.h5 while `simulation` runs (what `surge run` does): the file is created under
// the temporary name DIR/.results.h5.partial (checked writable before the first step), every
// recorder block is appended as it fills, and commit() adds the envelopes, writes summary.json and
// renames both. With FileWork::alongside (the default) the file's groups, datasets and attributes are
// made, and its blocks written, on a thread of its own while the run steps, also when
// every hardware thread steps (that work is serial and waits on HDF5 and the kernel; it fills the
// time the stepping threads spend at their barriers: docs/performance.md §Threads). With
// FileWork::onRunThread, or when no thread can be had, all of it is done on the run's thread, the
// datasets before the first step. The recorder's sample blocks are not copied: the file's thread
// writes each from the recorder's storage while the run fills a second (RecordingSink::takeSamples).
// Destroyed without commit() (a NumericalFailure, any exception), it removes the temporary files,
// and DIR itself when it created it, so no partial or corrupt output is left behind. Must be
// created (or attached) before the first step, and must outlive the simulation's steps, which hand
// it their blocks; the file's thread reads only the outputs' own copies (of the network, or the
// simulation's network when made from the simulation, which must then outlive the outputs).
// It can also be started from the network alone, before its Simulation is set up (what `surge run`
// does): the file is then made while the simulation solves its steady state and builds its
// segments (0.3 s of a 10 226-pipe network), and attach() hands it the simulation before its first
// step. A network the time-step plan rejects throws InputError before anything is written.
// Throws OutputError, also from a block handed on or from commit() when the work on the file's
// thread failed (e.g. a full disk): the next block after the failure, or the commit, reports it.
enum class FileWork { alongside, onRunThread };

class StreamedRunOutputs final : public RecordingSink {
 public:
  StreamedRunOutputs(Simulation& simulation, const std::string& directory, FileWork work = FileWork::alongside);
  // Starts the outputs of a run of `network` (copied); attach its Simulation before the first step.
  StreamedRunOutputs(const NetworkDefinition& network, const std::string& directory, FileWork work = FileWork::alongside);
  // The simulation of the network the outputs were started for, before its first step: from then
  // on it streams its recording here. Throws std::logic_error, and leaves the simulation as it was,
  // for a simulation of another network (other nodes, pipes, probes, profiles, envelopes, strides or
  // planned rows) or when one is attached already.
  void attach(Simulation& simulation);
  ~StreamedRunOutputs() override;
  StreamedRunOutputs(const StreamedRunOutputs&) = delete;
  StreamedRunOutputs& operator=(const StreamedRunOutputs&) = delete;
  void commit();

  void appendSamples(const SampleBlock& block) override;
  void appendProfile(const ProfileBlock& block) override;
  // Alongside, the block is written from its own storage on the file's thread, and the recorder
  // fills the other of two storages meanwhile (waiting only when that one is not written yet);
  // otherwise it is written here, and the same storage comes back.
  std::shared_ptr<SampleStorage> takeSamples(const SampleBlock& block, std::shared_ptr<SampleStorage> storage) override;
  bool keepsSampleBlocks() const override;

 private:
  void start(const TimeStepPlan& plan, FileWork work);  // of the outputs' network
  struct State;
  std::unique_ptr<State> state_;
};

// Whether a results.h5 this process wrote could not be closed: when one of HDF5's own writes failed
// (a full disk while the file was made or closed), HDF5 1.10 cannot close the file and leaves it
// open, and its termination at exit then crashes on it. A program should then end with std::_Exit
// (after flushing its streams); the file itself is removed already.
bool resultsFileLeftOpen();

// The summary as JSON text (the content of summary.json).
std::string summaryJson(const Simulation& simulation);

// A few lines for the terminal: peak and minimum heads, where and when, run time.
std::string summaryText(const Simulation& simulation);

}  // namespace surge
