// The same run twice gives bitwise identical results (issue #5): no uninitialised state, no order
// that depends on addresses or timing. And the same run on 1, 2 or 3 threads gives bitwise identical
// results (issue #8): every pipe and node is computed by the same code whatever the partition, and
// the reductions (the failure check's verdict, the mass balance's sums) stay serial in a fixed order,
// and the recording writes every value to its own place whichever worker records it. Checked on
// a network that exercises both solvers, a history friction term, pre-smoothing and every recorded
// quantity, and on the 182-pipe looped grid of networks/large.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>

#include "simulation/recorder.hpp"
#include "surge/results_writer.hpp"
#include "test_networks.hpp"
#include "copy_of.hpp"

namespace surge {
namespace {

// The mixed network with Vardy–Brown friction everywhere and SPH pre-smoothing on its SPH pipe, so
// the windows of pre-smoothing fall on one worker's block. `duration` s (the file's when absent).
NetworkDefinition mixedNetwork(std::optional<double> duration = std::nullopt) {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/mixed_moc_sph_series.yaml"));
  RunOverrides overrides;
  overrides.friction = FrictionModel::vardy_brown;
  overrides.duration = duration;
  applyOverrides(network, overrides);
  for (PipeDefinition& pipe : network.pipes) {
    if (pipe.solver == SolverKind::sph) {
      SphSettings settings = network.sphOf(pipe);
      settings.presmoothingSteps = 3;
      pipe.sph = settings;
    }
  }
  return network;
}

struct RunResult {
  Recording recording;
  std::vector<std::vector<double>> finalHeads, finalFlows;  // [pipe][point]
  MassBalanceReport massBalance;
};

RunResult runOn(NetworkDefinition network, int threads) {
  Simulation simulation(std::move(network));
  simulation.setThreads(threads);
  simulation.run();
  RunResult run{simulation.recording(), {}, {}, simulation.massBalance()};
  for (std::size_t p = 0; p < simulation.network().pipes.size(); ++p) {
    run.finalHeads.push_back(testing::copyOf(simulation.pipeHeads(static_cast<int>(p))));
    run.finalFlows.push_back(testing::copyOf(simulation.pipeFlows(static_cast<int>(p))));
  }
  return run;
}

bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool bitwiseEqual(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void expectBitwiseEqual(const RunResult& first, const RunResult& second) {
  const Recording &a = first.recording, &b = second.recording;
  ASSERT_TRUE(bitwiseEqual(a.time, b.time));
  ASSERT_EQ(a.nodeHead.size(), b.nodeHead.size());
  for (std::size_t n = 0; n < a.nodeHead.size(); ++n) EXPECT_TRUE(bitwiseEqual(a.nodeHead[n], b.nodeHead[n])) << "node " << n;
  for (std::size_t n = 0; n < a.nodeExtremes.size(); ++n) {
    EXPECT_TRUE(bitwiseEqual(a.nodeExtremes[n].headMax, b.nodeExtremes[n].headMax)) << "node " << n;
    EXPECT_TRUE(bitwiseEqual(a.nodeExtremes[n].headMin, b.nodeExtremes[n].headMin)) << "node " << n;
  }
  ASSERT_EQ(a.pipeEnds.size(), b.pipeEnds.size());
  for (std::size_t p = 0; p < a.pipeEnds.size(); ++p) {
    EXPECT_TRUE(bitwiseEqual(a.pipeEnds[p].flowStart, b.pipeEnds[p].flowStart)) << "pipe " << p;
    EXPECT_TRUE(bitwiseEqual(a.pipeEnds[p].flowEnd, b.pipeEnds[p].flowEnd)) << "pipe " << p;
    EXPECT_TRUE(bitwiseEqual(a.pipeEnds[p].headStart, b.pipeEnds[p].headStart)) << "pipe " << p;
    EXPECT_TRUE(bitwiseEqual(a.pipeEnds[p].headEnd, b.pipeEnds[p].headEnd)) << "pipe " << p;
    EXPECT_TRUE(bitwiseEqual(first.finalHeads[p], second.finalHeads[p])) << "pipe " << p;
    EXPECT_TRUE(bitwiseEqual(first.finalFlows[p], second.finalFlows[p])) << "pipe " << p;
  }
  for (std::size_t k = 0; k < a.probes.size(); ++k) {
    EXPECT_TRUE(bitwiseEqual(a.probes[k].head, b.probes[k].head));
    EXPECT_TRUE(bitwiseEqual(a.probes[k].flow, b.probes[k].flow));
  }
  for (std::size_t k = 0; k < a.envelopes.size(); ++k) {
    EXPECT_TRUE(bitwiseEqual(a.envelopes[k].headMax, b.envelopes[k].headMax));
    EXPECT_TRUE(bitwiseEqual(a.envelopes[k].headMin, b.envelopes[k].headMin));
  }
  EXPECT_TRUE(bitwiseEqual(first.massBalance.largestError, second.massBalance.largestError));
  EXPECT_TRUE(bitwiseEqual(first.massBalance.largestStoredChange, second.massBalance.largestStoredChange));
}

TEST(Determinism, TheSameRunTwiceIsBitwiseIdentical) { expectBitwiseEqual(runOn(mixedNetwork(), 1), runOn(mixedNetwork(), 1)); }

// Shortened runs keep the suite fast: 0.2 s takes the closure front through the narrow and the SPH
// pipe (and covers the pre-smoothing windows), 1.5 s lets the grid's closure (0.5 … 1 s) spread
// through its loops.
TEST(Determinism, ThreadCountDoesNotChangeAMixedNetworksResults) {
  const RunResult serial = runOn(mixedNetwork(0.2), 1);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expectBitwiseEqual(serial, runOn(mixedNetwork(0.2), threads));
  }
}

TEST(Determinism, ThreadCountDoesNotChangeALargeGridsResults) {
  NetworkDefinition grid = loadNetworkFile(testing::sourcePath("networks/large/grid_10x10.yaml"));
  RunOverrides overrides;
  overrides.duration = 1.5;
  applyOverrides(grid, overrides);
  ASSERT_GE(grid.pipes.size(), 150U);  // enough pipes that every worker gets a block of many
  const RunResult serial = runOn(grid, 1);
  EXPECT_GT(serial.recording.time.size(), 10U);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expectBitwiseEqual(serial, runOn(grid, threads));
  }
}

// The node kinds with their own solves and time tables (inline valve, emitter junction, reservoir head
// table, end valve from its loss coefficient): each worker solves only its own.
TEST(Determinism, ThreadCountDoesNotChangeNetworksWithEveryNodeKind) {
  for (const char* file : {"networks/inline_valve.yaml", "networks/emitter_demand.yaml"}) {
    SCOPED_TRACE(file);
    const NetworkDefinition network = loadNetworkFile(testing::sourcePath(file));
    const RunResult serial = runOn(network, 1);
    expectBitwiseEqual(serial, runOn(network, 2));
  }
}

// check(series of a, the same series of b, "node n" or "pipe p") for every node head and pipe end series.
template <class Check>
void forEachNodeAndEndSeries(const Recording& a, const Recording& b, Check check) {
  for (std::size_t n = 0; n < b.nodeHead.size(); ++n) check(a.nodeHead[n], b.nodeHead[n], "node " + std::to_string(n));
  for (std::size_t p = 0; p < b.pipeEnds.size(); ++p) {
    for (auto series : {&Recording::PipeEnds::flowStart, &Recording::PipeEnds::flowEnd, &Recording::PipeEnds::headStart,
                        &Recording::PipeEnds::headEnd}) {
      check(a.pipeEnds[p].*series, b.pipeEnds[p].*series, "pipe " + std::to_string(p));
    }
  }
}

// A block of sample columns of Recorder::kSmallestStreamedBlockBytes or more is written with
// non-temporal stores (src/simulation/recorder.hpp), which the small runs above never do. The
// 182-pipe grid sampled at every step for 2.5 s, with 40 probes (1400 steps: a block of 1024 rows
// of 545 stored columns, 4.5 MB, handed on during the run, then a partial one) takes that path:
// without the probes its 465 columns (a pipe end's head is its node's column) make 3.8 MB, which
// does not, and the test said so (Recorder::streamsColumnsOf). Checked at every row: the
// time is the step's, the end series of three pipes are the first and last points of their
// profiles (recorded every step through a buffer of their own), every node's head is the head at
// the ends of the pipes that meet there, the first rows are those of a run
// of 0.1 s (57 rows, 0.4 MB, ordinary stores), and two threads (each worker fences its own stores
// before the step's barrier) record the same bits as one.
TEST(Determinism, LargeBlocksOfSeriesAreRecordedLikeSmallOnes) {
  auto gridSampledEveryStep = [](double duration, bool withProfiles) {
    NetworkDefinition grid = loadNetworkFile(testing::sourcePath("networks/large/grid_10x10.yaml"));
    RunOverrides overrides;
    overrides.duration = duration;
    overrides.samplingInterval = 1e-9;  // below Δt: every step
    applyOverrides(grid, overrides);
    // Probes half-way along the first 40 pipes: two stored columns each, against the node heads'.
    for (std::size_t p = 0; p < 40; ++p) {
      grid.outputs.probes.push_back({"probe_" + std::to_string(p), grid.pipes[p].name, 0.5 * grid.pipes[p].length, SourceLocation{}});
    }
    if (withProfiles) {
      for (std::size_t p : {std::size_t{0}, grid.pipes.size() / 2, grid.pipes.size() - 1}) {
        grid.outputs.profilePipes.emplace_back(grid.pipes[p].name, SourceLocation{});
      }
      grid.outputs.profileInterval = 1e-9;
    }
    return grid;
  };
  auto runOf = [](NetworkDefinition network, int threads, bool expectStreamedBlock) {
    auto simulation = std::make_unique<Simulation>(std::move(network));
    simulation->setThreads(threads);
    EXPECT_EQ(Recorder::streamsColumnsOf(simulation->recording()), expectStreamedBlock);
    simulation->run();
    return simulation;
  };
  const auto shortRun = runOf(gridSampledEveryStep(0.1, false), 1, false);
  const Recording& prefix = shortRun->recording();
  ASSERT_GT(prefix.time.size(), 2 * Recorder::stagedRowsPerGroup() + 1);  // whole groups and a partial one
  auto startsWith = [](const std::vector<double>& series, const std::vector<double>& first) {
    return series.size() > first.size() && std::memcmp(series.data(), first.data(), first.size() * sizeof(double)) == 0;
  };
  std::unique_ptr<Simulation> oneThread;
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    auto longRun = runOf(gridSampledEveryStep(2.5, true), threads, true);
    const Recording& r = longRun->recording();
    const std::size_t rows = r.time.size();
    ASSERT_GT(rows, 1024U + Recorder::stagedRowsPerGroup());  // a full block and more
    for (std::size_t row = 0; row < rows; ++row) {
      ASSERT_EQ(r.time[row], static_cast<double>(row) * r.time[1]) << "row " << row;  // time = step · Δt
    }
    ASSERT_EQ(r.profiles.size(), 3U);
    for (const Recording::Profile& profile : r.profiles) {
      const Recording::PipeEnds& ends = r.pipeEnds[profile.pipe];
      const std::size_t points = profile.position.size();
      ASSERT_EQ(profile.time.size(), rows);
      for (std::size_t row = 0; row < rows; ++row) {
        const double* head = profile.head.data() + row * points;
        const double* flow = profile.flow.data() + row * points;
        ASSERT_TRUE(bitwiseEqual(ends.headStart[row], head[0]) && bitwiseEqual(ends.headEnd[row], head[points - 1]) &&
                    bitwiseEqual(ends.flowStart[row], flow[0]) && bitwiseEqual(ends.flowEnd[row], flow[points - 1]))
            << "pipe " << profile.pipe << ", row " << row;
      }
    }
    // Every node's head column at every row, against the ends of the pipes that meet there (a pipe's
    // end takes its node's head).
    const NetworkDefinition& network = longRun->network();
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const auto start = network.findNode(network.pipes[p].startNode) - network.nodes.data();
      const auto end = network.findNode(network.pipes[p].endNode) - network.nodes.data();
      ASSERT_TRUE(bitwiseEqual(r.nodeHead[start], r.pipeEnds[p].headStart)) << "pipe " << p << " and its start node";
      ASSERT_TRUE(bitwiseEqual(r.nodeHead[end], r.pipeEnds[p].headEnd)) << "pipe " << p << " and its end node";
    }
    EXPECT_TRUE(startsWith(r.time, prefix.time));
    forEachNodeAndEndSeries(r, prefix, [&](const std::vector<double>& series, const std::vector<double>& first,
                                           const std::string& where) { EXPECT_TRUE(startsWith(series, first)) << where; });
    if (!oneThread) {
      oneThread = std::move(longRun);
      continue;
    }
    forEachNodeAndEndSeries(r, oneThread->recording(), [&](const std::vector<double>& series, const std::vector<double>& serial,
                                                           const std::string& where) { EXPECT_TRUE(bitwiseEqual(series, serial)) << where; });
  }
}

TEST(Determinism, ThreadsAreCappedAtOnePerPipe) {
  Simulation simulation(mixedNetwork());
  EXPECT_EQ(simulation.threads(), 1);
  simulation.setThreads(8);
  EXPECT_EQ(simulation.threads(), 3);  // three pipes
  simulation.setThreads(0);            // one per hardware thread, still at most one per pipe
  EXPECT_GE(simulation.threads(), 1);
  EXPECT_LE(simulation.threads(), 3);
}

TEST(Determinism, SummaryReportsThreadsAndPeakMemory) {
  Simulation simulation(mixedNetwork(0.05));
  simulation.setThreads(2);
  simulation.run();
  const nlohmann::json summary = nlohmann::json::parse(summaryJson(simulation));
  EXPECT_EQ(summary["threads"], 2);
  // The test process has mapped GoogleTest, surge and the C++ runtime and run a network: its peak
  // resident memory is well above 1 MiB whatever the machine (a unit mix-up of KiB would fail this).
  EXPECT_GT(summary["peak_rss_bytes"].get<double>(), 1024.0 * 1024.0);
  EXPECT_EQ(summary["units"]["peak_rss_bytes"].get<std::string>().rfind("bytes", 0), 0U);
}

}  // namespace
}  // namespace surge
