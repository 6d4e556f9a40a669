// The results.h5 layout (docs/cli.md#resultsh5) written as a RecordingSink: metadata, groups and
// datasets of their final size when opened, every block written in place as it comes, envelopes at
// the end.
#pragma once

#include <memory>
#include <string>

#include "surge/recording_sink.hpp"
#include "surge/simulation.hpp"

namespace surge {

class ResultsFile final : public RecordingSink {
 public:
  // Creates (truncates) `path` for a run of `network` at time step `timeStep` (s), with `samples`
  // rows per time series and `profileRows` per profile. Of `recording` only the layout is read
  // (probes, inline valves, profiles: what they are and where; recordingLayout gives it before the
  // run is set up, simulation.recording() after), which a run does not change: so the file can be
  // created on another thread while the run is set up and steps. Throws H5::Exception.
  ResultsFile(const NetworkDefinition& network, double timeStep, const Recording& recording, const std::string& path,
              std::size_t samples, std::size_t profileRows);
  ~ResultsFile() override;
  void appendSamples(const SampleBlock& block) override;
  void appendProfile(const ProfileBlock& block) override;
  // Writes the envelopes from the finished recording and closes the file; throws H5::Exception
  // when a dataset did not receive all its rows.
  void finish(const Recording& recording);

 private:
  struct Datasets;
  std::unique_ptr<Datasets> datasets_;
};

}  // namespace surge
