// `surge regress record|compare` through the built binary: a recorded network compares ok, a tampered
// golden value beyond tolerance is reported with element and time (exit 1), a missing golden file or a
// changed column set is an error naming the file; the golden file reader and comparison directly.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "regress/golden_comparison.hpp"
#include "regress/golden_file.hpp"
#include "surge/diagnostics.hpp"
#include "surge_command.hpp"
#include "test_networks.hpp"

namespace surge {
namespace {

using CommandResult = testing::SurgeCommandResult;

CommandResult runSurge(const std::string& arguments, const std::filesystem::path& directory) {
  return testing::runSurgeCommand("", arguments, directory / "output.txt");
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void writeText(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

class RegressCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() /
                 ("surge_regress_test_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
    network_ = testing::sourcePath("networks/tee_with_dead_end.yaml");
    golden_ = directory_ / "golden";
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  CommandResult record() { return runSurge("regress record " + network_ + " --golden " + golden_.string(), directory_); }
  CommandResult compare(const std::string& extra = "") {
    return runSurge("regress compare " + network_ + " --golden " + golden_.string() + " " + extra, directory_);
  }
  std::filesystem::path goldenFile() const { return golden_ / "tee_with_dead_end.csv"; }

  std::filesystem::path directory_, golden_;
  std::string network_;
};

TEST_F(RegressCommand, RecordThenCompareIsOk) {
  const CommandResult recorded = record();
  ASSERT_EQ(recorded.exitCode, 0) << recorded.output;
  const std::string text = readText(goldenFile());
  EXPECT_EQ(text.rfind("# surge " SURGE_VERSION, 0), 0u) << text.substr(0, 200);
  EXPECT_NE(text.find("tee_with_dead_end.yaml"), std::string::npos);
  EXPECT_NE(text.find("\ntime,tank:head,tee:head,outlet:head,stub_end:head,main:flow_start,main:flow_end,"),
            std::string::npos);
  const CommandResult compared = compare();
  EXPECT_EQ(compared.exitCode, 0) << compared.output;
  EXPECT_NE(compared.output.find("tee_with_dead_end.yaml: ok"), std::string::npos) << compared.output;
  EXPECT_NE(compared.output.find("1e-06 m"), std::string::npos) << compared.output;
  EXPECT_NE(compared.output.find("1e-09 m^3/s"), std::string::npos) << compared.output;
}

TEST_F(RegressCommand, TamperedHeadIsReportedWithElementAndTime) {
  ASSERT_EQ(record().exitCode, 0);
  // Row of sample 100 (line 1 comment, line 2 header): add 1 mm to the head of node 'tee' (column 2).
  std::istringstream lines(readText(goldenFile()));
  std::string line, text;
  std::string tamperedTime;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (number == 103) {
      std::vector<std::string> fields;
      std::stringstream row(line);
      for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
      tamperedTime = fields[0];
      char value[64];
      std::snprintf(value, sizeof value, "%.17g", std::stod(fields[2]) + 1e-3);
      fields[2] = value;
      line.clear();
      for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
    }
    text += line + "\n";
  }
  writeText(goldenFile(), text);
  const CommandResult compared = compare();
  EXPECT_EQ(compared.exitCode, 1) << compared.output;
  EXPECT_NE(compared.output.find("'tee:head'"), std::string::npos) << compared.output;
  char time[64];
  std::snprintf(time, sizeof time, "t = %.9g s", std::stod(tamperedTime));
  EXPECT_NE(compared.output.find(time), std::string::npos) << compared.output << " (expected " << time << ")";
  EXPECT_NE(compared.output.find("0.001 m"), std::string::npos) << compared.output;
  EXPECT_NE(compared.output.find("flow within"), std::string::npos) << compared.output;
  // A tolerance above the change accepts it.
  EXPECT_EQ(compare("--head-tolerance 0.01").exitCode, 0);
}

TEST_F(RegressCommand, MissingGoldenFileIsAnErrorNamingTheFile) {
  const CommandResult compared = compare();
  EXPECT_EQ(compared.exitCode, 1) << compared.output;
  EXPECT_NE(compared.output.find(goldenFile().string() + ": error: no golden file"), std::string::npos)
      << compared.output;
}

TEST_F(RegressCommand, DifferentColumnsOrTimesAreErrorsNamingTheFile) {
  ASSERT_EQ(record().exitCode, 0);
  const std::string original = readText(goldenFile());
  std::string renamed = original;
  renamed.replace(renamed.find("tee:head"), 8, "tea:head");
  writeText(goldenFile(), renamed);
  CommandResult compared = compare();
  EXPECT_EQ(compared.exitCode, 1) << compared.output;
  EXPECT_NE(compared.output.find(goldenFile().string() + ": error: the golden file's columns differ"),
            std::string::npos)
      << compared.output;
  EXPECT_NE(compared.output.find("tea:head"), std::string::npos) << compared.output;

  // The run's samples: the data rows of the recorded file (every line but the comments and the header).
  long samples = -1;
  for (std::size_t start = 0; start < original.size();) {
    if (original[start] != '#') ++samples;
    const std::size_t end = original.find('\n', start);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  writeText(goldenFile(), original.substr(0, original.rfind('\n', original.size() - 2) + 1));  // last row dropped
  compared = compare();
  EXPECT_EQ(compared.exitCode, 1) << compared.output;
  EXPECT_NE(compared.output.find(goldenFile().string() + ": error: the golden file has " + std::to_string(samples - 1) +
                                 " samples, the run " + std::to_string(samples)),
            std::string::npos)
      << compared.output;
}

TEST_F(RegressCommand, UsageErrorsExitWithTwo) {
  EXPECT_EQ(runSurge("regress", directory_).exitCode, 2);
  EXPECT_EQ(runSurge("regress compare " + network_, directory_).exitCode, 2);  // no --golden
  EXPECT_EQ(runSurge("regress compare --golden " + golden_.string(), directory_).exitCode, 2);
  EXPECT_EQ(runSurge("regress compare " + network_ + " --golden x --head-tolerance -1", directory_).exitCode, 2);
}

TEST(GoldenFile, MalformedValueIsLocated) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("surge_regress_malformed_" + std::to_string(::getpid()) + ".csv");
  writeText(path, "# comment\ntime,a:head,p:flow_start\n0,1.5,2\n0.1,x,2\n");
  try {
    regress::readGoldenFile(path.string());
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string() + ":4:5: error: `x` is not a number (column a:head)"),
              std::string::npos)
        << error.what();
  }
  std::filesystem::remove(path);
}

TEST(GoldenComparison, WorstDifferencePerQuantity) {
  regress::GoldenTable golden{{"time", "a:head", "b:head", "p:flow_end"}, {{0, 1}, {10, 10}, {20, 20}, {1e-3, 1e-3}}};
  regress::GoldenTable run = golden;
  run.values[1][1] = 10 + 5e-7;  // within 1e-6 m
  run.values[2][1] = 20 + 3e-6;  // beyond
  run.values[3][0] = 1e-3 + 5e-10;
  const regress::Tolerances tolerances;
  const regress::GoldenComparison comparison = regress::compareTables(run, golden, tolerances, "g.csv");
  EXPECT_FALSE(comparison.ok());
  EXPECT_TRUE(comparison.head.exceeded);
  EXPECT_EQ(comparison.head.column, "b:head");
  EXPECT_DOUBLE_EQ(comparison.head.time, 1.0);
  EXPECT_NEAR(comparison.head.largest, 3e-6, 1e-12);
  EXPECT_FALSE(comparison.flow.exceeded);
  EXPECT_EQ(comparison.flow.column, "p:flow_end");
  EXPECT_DOUBLE_EQ(comparison.flow.time, 0.0);
  // NaN in the run but not in the golden file counts as drift.
  run.values[3][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(regress::compareTables(run, golden, tolerances, "g.csv").flow.exceeded);
}

}  // namespace
}  // namespace surge
