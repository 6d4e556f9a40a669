// The results.h5 layout (docs/cli.md#resultsh5) written as a RecordingSink: metadata, groups and
// empty extendible datasets when opened, every block appended as it comes, envelopes at the end.
#pragma once

#include <memory>
#include <string>

#include "surge/recording_sink.hpp"
#include "surge/simulation.hpp"

namespace surge {

class ResultsFile final : public RecordingSink {
 public:
  // Creates (truncates) `path` for `simulation`, whose Recording gives the profiles, probes and
  // block lengths. Throws H5::Exception when the file cannot be created.
  ResultsFile(const Simulation& simulation, const std::string& path);
  ~ResultsFile() override;
  void appendSamples(const SampleBlock& block) override;
  void appendProfile(const ProfileBlock& block) override;
  // Writes the envelopes from the finished recording and closes the file.
  void finish(const Recording& recording);

 private:
  struct Datasets;
  std::unique_ptr<Datasets> datasets_;
};

}  // namespace surge
