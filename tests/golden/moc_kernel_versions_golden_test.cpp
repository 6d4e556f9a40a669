// Whole runs on each MOC kernel version (SURGE_MOC_KERNEL, src/util/instruction_set.hpp; it also picks
// the convolution friction update's version, friction/unsteady_friction.cpp):
// every shipped network against its golden series. The goldens are recorded with the widest version
// of the recording machine; the fused versions reproduce them bit for bit (the unit test compares the
// versions), and the unfused baseline that x86-64 processors without FMA run must stay within the
// goldens' tolerances (1e-6 m, 1e-9 m³/s) over the whole of every run, not only in one step.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "segment/moc_interior_kernel.hpp"
#include "surge_command.hpp"
#include "test_networks.hpp"

namespace surge {
namespace {

std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::string compareEveryShippedNetwork() {
  std::string arguments = "regress compare";
  for (const std::string& file : testing::shippedNetworkFiles()) arguments.append(" ").append(quoted(file));
  return arguments.append(" --golden ").append(quoted(testing::sourcePath("tests/golden/networks")));
}

TEST(MocKernelVersions, EveryAvailableVersionReproducesTheGoldens) {
  const std::filesystem::path capture = std::filesystem::temp_directory_path() / "surge_moc_kernel_versions.txt";
  for (const InstructionSet set : {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512}) {
    if (!instructionSetAvailable(set)) continue;
    const std::string version = instructionSetName(set);
    const testing::SurgeCommandResult result =
        testing::runSurgeCommand("SURGE_MOC_KERNEL=" + version, compareEveryShippedNetwork(), capture);
    EXPECT_EQ(result.exitCode, 0) << version << ":\n" << result.output;
  }
  std::filesystem::remove(capture);
}

TEST(MocKernelVersions, AnUnknownVersionIsRefusedBeforeAnythingRuns) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "surge_moc_kernel_refused";
  std::filesystem::remove_all(out);
  const std::filesystem::path capture = std::filesystem::temp_directory_path() / "surge_moc_kernel_refused.txt";
  const testing::SurgeCommandResult result = testing::runSurgeCommand(
      "SURGE_MOC_KERNEL=sse9",
      "run " + quoted(testing::sourcePath("networks/short_pipe.yaml")) + " --quiet --out " + quoted(out.string()),
      capture);
  EXPECT_EQ(result.exitCode, 2) << result.output;  // a usage error
  EXPECT_NE(result.output.find("SURGE_MOC_KERNEL=sse9: no such MOC kernel version"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("baseline"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(capture);
}

}  // namespace
}  // namespace surge
