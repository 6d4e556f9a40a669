// Failure detection at run time (issue #7): a diverging network stops with NumericalFailure naming
// the pipe, the time and the likely cause; the command line exits 3 and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "stability_support.hpp"
#include "surge/results_writer.hpp"

namespace surge {
namespace {

namespace fs = std::filesystem;

// The seed's forward Euler on an SPH pipe, forced: it diverges within ~100 steps (docs/sph.md).
const char* kDiverging = testing::kDivergingNetwork;

struct CommandResult {
  int exitStatus = -1;
  std::string standardError;
};

CommandResult runSurge(const std::string& arguments) {
  const std::string command = std::string("'") + SURGE_BINARY + "' " + arguments + " 2>&1 1>/dev/null";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (const std::size_t count = std::fread(buffer.data(), 1, buffer.size(), pipe)) result.standardError.append(buffer.data(), count);
  const int status = pclose(pipe);
  result.exitStatus = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(FailureDetection, DivergingRunStopsNamingThePipeTimeAndCause) {
  Simulation simulation(testing::networkFromText(kDiverging));
  try {
    simulation.run();
    FAIL() << "the diverging run was not stopped";
  } catch (const NumericalFailure& failure) {
    const std::string message = failure.what();
    EXPECT_EQ(failure.element(), "pipe 'seed_pipe'");
    EXPECT_NE(message.find("numerical failure in pipe 'seed_pipe' at t = "), std::string::npos) << message;
    EXPECT_NE(message.find("likely cause: SPH pipe"), std::string::npos) << message;
    EXPECT_NE(message.find("outside the measured stable range"), std::string::npos) << message;
    // Stopped by the runaway bound, before any overflow: the last state is still finite.
    EXPECT_NE(message.find("runaway bound"), std::string::npos) << message;
    EXPECT_LT(simulation.stepsTaken(), simulation.plan().steps);
  }
}

// A stable integrator at an α·Cr inside its measured range, but at a smoothing ratio the range was not
// measured at: the seed's rig with ψ = 2.5 diverges within 0.01 s (sph_settings.hpp). The likely cause
// names ψ instead of sending the user to the friction model and the maneuver.
TEST(FailureDetection, UnmeasuredSmoothingRatioIsNamedAsTheLikelyCause) {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml"));
  RunOverrides overrides;
  overrides.solver = SolverKind::sph;
  applyOverrides(network, overrides);
  network.defaultSph.smoothingRatio = 2.5;
  network.duration = 0.05;
  ASSERT_FALSE(sphStabilityProblem(network.defaultSph, 1.0));  // inside the α·Cr range: it runs unforced
  Simulation simulation(network);
  try {
    simulation.run();
    FAIL() << "the run at psi = 2.5 did not diverge";
  } catch (const NumericalFailure& failure) {
    const std::string message = failure.what();
    EXPECT_NE(message.find("measured at smoothing ratio psi = 1.4, but this pipe has psi = 2.5"), std::string::npos)
        << message;
    EXPECT_EQ(message.find("is inside the measured stable range, so check"), std::string::npos) << message;
  }
}

// The same diverging pipe behind a stable MOC pipe and a junction, so that two workers share the
// network: the failure scan runs per worker in the pipe stage and the whole check only when a scan
// fails (docs/performance.md §Threads).
const char* kDivergingBehindAJunction = R"(fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 1.0, time_step: {courant: 0.994}}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.003926990816987241, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: feed, from: reservoir, to: joint, length: 100.0, diameter: 0.1, wave_speed: 1000.0, solver: moc}
  - {name: seed_pipe, from: joint, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0,
     solver: sph, sph: {integrator: forward_euler, force: true}}
)";

TEST(FailureDetection, TwoThreadsStopAtTheSameStepWithTheSameMessage) {
  std::string messages[2];
  long steps[2] = {0, 0};
  std::size_t samples[2] = {0, 0};
  for (int threads = 1; threads <= 2; ++threads) {
    Simulation simulation(testing::networkFromText(kDivergingBehindAJunction));
    simulation.setThreads(threads);
    ASSERT_EQ(simulation.threads(), threads);
    try {
      simulation.run();
      FAIL() << "the diverging run was not stopped on " << threads << " thread(s)";
    } catch (const NumericalFailure& failure) {
      EXPECT_EQ(failure.element(), "pipe 'seed_pipe'");
      messages[threads - 1] = failure.what();
    }
    steps[threads - 1] = simulation.stepsTaken();
    samples[threads - 1] = simulation.recording().time.size();
  }
  EXPECT_EQ(messages[0], messages[1]);
  EXPECT_EQ(steps[0], steps[1]);
  EXPECT_LT(steps[0], 1000);
  // The failing step is not in the series on either (threaded workers write its row, uncounted).
  EXPECT_EQ(samples[0], samples[1]);
}

TEST(FailureDetection, CommandLineExitsThreeAndWritesNothing) {
  const fs::path directory = fs::temp_directory_path() / ("surge_failure_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  fs::create_directories(directory);
  const fs::path network = directory / "diverging.yaml", out = directory / "out";
  std::ofstream(network) << kDiverging;
  const CommandResult result = runSurge("run --quiet '" + network.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(result.exitStatus, 3) << result.standardError;
  EXPECT_NE(result.standardError.find("numerical failure in pipe 'seed_pipe' at t = "), std::string::npos)
      << result.standardError;
  EXPECT_NE(result.standardError.find("likely cause"), std::string::npos) << result.standardError;
  EXPECT_FALSE(fs::exists(out / "results.h5"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // results.h5 was streamed while the run stepped: its temporary file and the output directory the
  // run created are removed again.
  EXPECT_FALSE(fs::exists(out)) << "the output directory created for the failed run is left behind";
  // Into an existing directory: nothing new in it, no temporary file.
  fs::create_directories(out);
  EXPECT_EQ(runSurge("run --quiet '" + network.string() + "' --out '" + out.string() + "'").exitStatus, 3);
  EXPECT_TRUE(fs::is_empty(out)) << "a failed run left files in " << out;
  fs::remove_all(directory);
}

TEST(FailureDetection, StreamedOutputsOfAFailedRunAreRemoved) {
  const fs::path out = fs::temp_directory_path() / ("surge_failure_stream_" + std::to_string(::getpid()));
  fs::remove_all(out);
  Simulation simulation(testing::networkFromText(kDiverging));
  {
    StreamedRunOutputs outputs(simulation, out.string());
    // The temporary file exists before the first step (its datasets may still be being made on a
    // thread of its own alongside the run, results_writer.cpp; the removal waits for that).
    EXPECT_TRUE(fs::exists(out / ".results.h5.partial"));
    EXPECT_THROW(simulation.run(), NumericalFailure);
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(FailureDetection, RealTransientsStayFarBelowTheRunawayBound) {
  // The seed rig's full run is not flagged (its peak is 75 m, the bound 1000× (46 + 29) m).
  Simulation simulation(loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml")));
  EXPECT_NO_THROW(simulation.run());
}

}  // namespace
}  // namespace surge
