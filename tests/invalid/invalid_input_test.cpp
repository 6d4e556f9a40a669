// Bad input: every file under tests/invalid/cases/ must be rejected with an InputError whose
// diagnostics say what is wrong, what was expected, and exactly where (1-based line and column),
// all of them at once and in file order. The command line must exit 1 and write nothing.
// To add a case: put a small file starting with "# Bad: <what is wrong>" in cases/ and add one row
// to kCases (a test fails for a file without a row).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "test_networks.hpp"

namespace {

namespace fs = std::filesystem;
using surge::testing::sourcePath;

struct ExpectedDiagnostic {
  int line;
  int column;
  std::string message;  // a substring of the diagnostic's message
};

struct InvalidCase {
  std::string file;  // under tests/invalid/cases/
  std::vector<ExpectedDiagnostic> diagnostics;
};

// Test names and failure messages show the file, not the bytes of the row.
void PrintTo(const InvalidCase& row, std::ostream* out) { *out << row.file; }

std::string casePath(const std::string& file) { return sourcePath("tests/invalid/cases/" + file); }

// One row per file; the expected diagnostics are listed in the order they must be reported.
const std::vector<InvalidCase> kCases = {
    // Reading the YAML text.
    {"empty_file.yaml", {{1, 1, "the network file is empty (expected a mapping with nodes and pipes)"}}},
    {"comment_only.yaml", {{1, 1, "the network file is empty"}}},
    {"yaml_syntax_error.yaml", {{5, 9, "YAML syntax error: end of map flow not found (expected a '}' closing the '{'"}}},
    {"tab_indentation.yaml", {{3, 10, "YAML syntax error: illegal map value (expected spaces for indentation, not tabs)"}}},
    {"bad_indentation.yaml", {{7, 4, "YAML syntax error: end of sequence not found (expected the keys of one mapping"}}},
    {"not_a_mapping.yaml", {{2, 1, "the network file must be a mapping of keys to values (got a list)"}}},
    {"missing_sections.yaml",
     {{2, 1, "the network file is missing 'simulation' (expected a mapping with 'duration' in s)"},
      {2, 1, "the network file is missing 'nodes' (expected a list of nodes)"},
      {2, 1, "the network file is missing 'pipes' (expected a list of pipes)"}}},
    {"empty_lists.yaml",
     {{4, 8, "'nodes' is an empty list (expected at least two nodes)"},
      {5, 8, "'pipes' is an empty list (expected at least one pipe)"}}},
    // Keys and values.
    {"unknown_key.yaml", {{18, 5, "unknown key 'lenght' in pipe 'main'; did you mean 'length'? (expected one of: name, from, to, length"}}},
    {"duplicate_key.yaml",
     {{20, 5, "duplicate key 'length' in pipe 'main', first given at " + casePath("duplicate_key.yaml") + ":18:5 (expected each key once)"}}},
    {"missing_value.yaml", {{15, 5, "pipe 'main' is missing 'diameter' (expected a number in m)"}}},
    {"empty_value.yaml", {{10, 5, "'head' in node 'tank' has no value (expected a number in m)"}}},
    {"empty_maneuver.yaml", {{12, 5, "'maneuver' in node 'valve' has no value (expected a mapping with 'type'"}}},
    {"wrong_type.yaml", {{18, 13, "'length' in pipe 'main' must be a number in m (got 'abc')"}}},
    {"wrong_type_list.yaml", {{19, 15, "'diameter' in pipe 'main' must be a number in m (got a list)"}}},
    {"non_positive_length.yaml", {{18, 13, "'length' in pipe 'main' must be positive (got 0 m)"}}},
    {"non_positive_diameter.yaml", {{19, 15, "'diameter' in pipe 'main' must be positive (got -0.1 m)"}}},
    {"non_positive_wave_speed.yaml", {{20, 17, "'wave_speed' in pipe 'main' must be positive (got 0 m/s)"}}},
    {"non_finite_duration.yaml", {{3, 13, "'duration' in simulation must be a finite number in s (got .inf)"}}},
    {"empty_name.yaml",
     {{11, 11, "'name' in a node is an empty name (expected a name)"},
      {17, 9, "'to' in pipe 'main' is an empty name (expected a name)"}}},
    {"name_with_slash.yaml",
     {{11, 12, "'name' in pipe 'main/upper' contains '/' (expected a name without '/', as each name becomes a group"}}},
    {"name_is_dot.yaml", {{9, 12, "'name' in node '.' is '.' (expected another name, as each name becomes a group"}}},
    {"unknown_node_type.yaml",
     {{9, 11, "unknown type 'resevoir' in node 'tank'; did you mean 'reservoir'? (expected one of: reservoir, junction, dead_end, end_valve, inline_valve)"}}},
    {"unknown_friction.yaml", {{21, 15, "unknown friction 'stedy' in pipe 'main'; did you mean 'steady'? (expected one of: none, steady, quasi_steady, zielke, vardy_brown, vardy_seed, iab)"}}},
    {"friction_option_of_other_model.yaml",
     {{23, 16, "unknown weights 'kagawa10' in the friction of pipe 'main'; did you mean 'kagawa'? (expected one of: trikha, kagawa, vitkovsky, surge14)"},
      {24, 7, "unknown key 'wall' in the friction of pipe 'main' (expected one of: model, update, weights)"}}},
    {"friction_mapping_errors.yaml",
     {{7, 42, "unknown update 'implicit' in the friction of defaults (expected one of: trikha, vitkovsky, exact_linear)"},
      {22, 15, "the friction of pipe 'main' is missing 'model' (expected one of: none, steady, quasi_steady, zielke"}}},
    {"friction_negative_coefficient.yaml",
     {{21, 41, "'coefficient' in the friction of pipe 'main' must be positive (got -0.03)"}}},
    {"sph_option_errors.yaml",
     {{23, 14, "'alpha' in the sph options of pipe 'main' must not be negative (got -1)"},
      {24, 19, "unknown integrator 'rk4' in the sph options of pipe 'main' (expected one of: forward_euler, symplectic_euler, ssp_rk3)"},
      {25, 14, "'force' in the sph options of pipe 'main' must be true or false (got 'maybe')"},
      {26, 27, "'presmoothing_steps' in the sph options of pipe 'main' must be a whole number ≥ 0 (got '2.5')"},
      {27, 7, "unknown key 'smoothing_ration' in the sph options of pipe 'main'; did you mean 'smoothing_ratio'?"}}},
    {"unknown_solver.yaml", {{6, 11, "unknown solver 'spm' in defaults; did you mean 'sph'? (expected one of: moc, sph)"}}},
    {"dx_and_reaches.yaml", {{16, 14, "pipe 'main' gives both 'dx' and 'reaches' (expected one of them)"}}},
    {"maneuver_end_before_start.yaml",
     {{17, 12, "'end' of the maneuver of node 'valve' must be later than 'start' (got 0.1 s ≤ 0.2 s)"}}},
    {"table_times_not_increasing.yaml",
     {{17, 12, "point times of the maneuver of node 'valve' must increase (got 0.05 s after 0.1 s)"}}},
    {"multiple_errors.yaml",
     {{13, 5, "unknown key 'hed' in node 'tank'; did you mean 'head'?"},
      {16, 19, "'initial_flow' in node 'valve' must be positive (got -0.001 m³/s)"},
      {20, 12, "'end' of the maneuver of node 'valve' must be later than 'start' (got 0.2 s ≤ 0.5 s)"},
      {26, 13, "'length' in pipe 'main' must be a number in m (got '100 m')"},
      {28, 15, "unknown friction 'turbulent' in pipe 'main' (expected one of: none, steady, quasi_steady, zielke, vardy_brown, vardy_seed, iab)"}}},
    // The network as a graph, and references between its parts.
    {"undefined_node.yaml",
     {{17, 9, "pipe 'main' ends at an undefined node 'valv'; did you mean 'valve'? (expected the name of a node defined in the file)"}}},
    {"duplicate_node.yaml",
     {{11, 5, "duplicate node name 'tank', first defined at " + casePath("duplicate_node.yaml") + ":8:5 (expected unique names)"}}},
    {"duplicate_pipe.yaml",
     {{23, 5, "duplicate pipe name 'main', first defined at " + casePath("duplicate_pipe.yaml") + ":17:5 (expected unique names)"}}},
    {"self_loop.yaml", {{25, 9, "pipe 'loop' runs from node 'middle' to itself (expected two different nodes)"}}},
    {"disconnected.yaml",
     {{14, 5, "node 'left' and 1 other node(s) are not connected to the rest of the network (expected one connected network)"}}},
    {"unconnected_node.yaml", {{14, 5, "node 'spare' is not connected to any pipe (expected at least one pipe)"}}},
    {"no_reservoir.yaml", {{1, 1, "no node fixes the head (expected at least one reservoir)"}}},
    {"dead_end_two_pipes.yaml", {{11, 5, "dead_end 'cap' has 2 pipes (expected exactly one; use a junction)"}}},
    {"interpolation_option_errors.yaml",
     {{12, 27, "SPH pipe 'particles' gives 'moc: {interpolation: ...}' (expected it on an MOC pipe only"},
      {14, 27, "unknown interpolation 'spaceline' in the moc options of pipe 'misspelt'; did you mean 'space_line'? (expected one of: none, space_line)"}}},
    {"step_reduction_too_deep.yaml",
     {{4, 49, "simulation.time_step.max_step_reduction is 0.800000 (expected a fraction in [0, 0.5]: below Δt_max/2 "
              "every pipe can be made exact by doubling its reaches, so a further search only adds cost)"}}},
    {"steady_pressure_below_vapour.yaml",
     {{8, 5, "node 'hilltop' would have a steady-state pressure head H − z of -40 m (H = 9.98 m, z = 50 m), below "
             "the vapour pressure head of -10.1 m: the network cannot deliver its demands there (expected smaller "
             "demands or emitter coefficients, lower elevations or higher reservoir heads)"}}},
    // Set-up of the simulation: the time-step plan.
    {"pipe_too_short_for_fixed_dt.yaml",
     {{14, 5, "MOC pipe 'short' (L = 0.3 m, c = 1000 m/s, L/c = 0.0003 s) is too short for one reach at Δt = 0.001 s: "
              "L/c < Δt·(1 − 0.05), so its one reach would run at c' = L/Δt = 300 m/s, a wave-speed adjustment of -70 %, "
              "beyond the bound of 5 % (expected Δt ≤ L/(c·(1 − 0.05)) = 0.000315789 s, the largest Δt that keeps one "
              "reach within the bound"}}},
    {"adjustment_beyond_bound.yaml",
     {{13, 5, "MOC pipe 'first' (L = 1.5 m, c = 1000 m/s, L/c = 0.0015 s) would need its wave speed adjusted by -25 % "
              "(2 reach(es) at Δt = 0.001 s), beyond the bound of 5 % (expected a Δt at which L/(N c Δt) is within the "
              "bound for a whole N: the largest is Δt = 0.000789474 s with 2 reach(es); or 'moc: {interpolation: space_line}'"},
      {14, 5, "MOC pipe 'second' (L = 4.4 m, c = 1000 m/s, L/c = 0.0044 s) would need its wave speed adjusted by 10 % "
              "(4 reach(es) at Δt = 0.001 s), beyond the bound of 5 % (expected a Δt at which L/(N c Δt) is within the "
              "bound for a whole N: the largest is Δt = 0.000926316 s with 5 reach(es)"}}},
    {"interpolation_needs_courant_one.yaml",
     {{13, 27, "MOC pipe 'coarse' with space-line interpolation would run at Courant number 2 (c Δt/Δx with Δx = 1 m, "
               "Δt = 0.002 s) (expected Courant ≤ 1: Δt ≤ Δx/c = 0.001 s, or a larger dx; never beyond Δt = L/c = 0.1 s"},
      {15, 27, "MOC pipe 'history' with space-line interpolation cannot use friction 'zielke' (expected none, steady or "
               "quasi_steady: unsteady friction keeps its history at grid points"}}},
    {"no_grid_size.yaml", {{9, 5, "pipe 'main' has no grid size (expected 'dx' in m or 'reaches' on the pipe"}}},
    {"table_not_starting_at_one.yaml",
     {{13, 7, "the maneuver table of node 'valve' starts at opening 0.5 (expected its first point at opening 1"}}},
    {"probe_beyond_pipe.yaml",
     {{14, 7, "probe 'far' at x = 150 m lies beyond the end of pipe 'main' (expected 0 ≤ x ≤ 100 m)"}}},
    {"undefined_output_pipe.yaml",
     {{14, 7, "probe 'middle' is on an undefined pipe 'mian'; did you mean 'main'?"},
      {15, 22, "outputs.profiles.pipes names an undefined pipe 'mian'; did you mean 'main'?"},
      {16, 21, "outputs.envelopes names an undefined pipe 'spare' (expected the name of a pipe defined in the file)"}}},
    {"duplicate_probe_name.yaml",
     {{15, 7, "duplicate probe name 'gauge', first defined at " + casePath("duplicate_probe_name.yaml") + ":14:7 (expected unique names)"},
      {17, 7, "duplicate probe name 'main@50.000000', first defined at " + casePath("duplicate_probe_name.yaml") +
                  ":16:7 (expected unique names; a probe without 'name' is called PIPE@X)"}}},
    {"profile_pipes_not_a_list.yaml",
     {{14, 12, "outputs.profiles.pipes is 'every' (expected a list of pipe names, or 'all' for every pipe)"}}},
    {"duplicate_output_pipe.yaml",
     {{14, 19, "outputs.profiles.pipes lists pipe 'main' again, first at " + casePath("duplicate_output_pipe.yaml") +
                   ":14:13 (expected each pipe once)"},
      {15, 21, "outputs.envelopes lists pipe 'main' again, first at " + casePath("duplicate_output_pipe.yaml") +
                   ":15:15 (expected each pipe once)"}}},
    {"inline_valve_three_pipes.yaml",
     {{6, 5, "inline_valve 'valve' has 3 pipe(s) (expected exactly two, one on each side of the valve"}}},
    {"valve_flow_and_loss_coefficient.yaml",
     {{8, 74, "node 'both' gives both 'initial_flow' and 'loss_coefficient' (expected one of them)"},
      {9, 5, "node 'neither' has neither 'initial_flow' nor 'loss_coefficient' (expected one of them"},
      {10, 66, "'diameter' of node 'bore' is used only with 'loss_coefficient'"}}},
    {"part_without_reservoir.yaml",
     {{8, 5, "no reservoir fixes the heads of the part of the network made of node(s) 'town', 'cap', 'valve' "
             "(downstream side) and pipe(s) 'main', 'stub'"}}},
    {"inline_valve_flow_uphill.yaml",
     {{8, 5, "inline valve 'valve' would need a steady-state head loss H_up − H_down of -10.000000 m"}}},
    {"head_table_times_not_increasing.yaml",
     {{7, 39, "point times of the head table of node 'tank' must increase (got 1.0 s after 2.0 s)"},
      {7, 51, "each point of the head table of node 'tank' must be a pair [time s, head m]"}}},
    {"multiple_graph_errors.yaml",
     {{11, 5, "duplicate node name 'mid'"},
      {12, 5, "dead_end 'cap' has 2 pipes"},
      {19, 34, "pipe 'fifth' ends at an undefined node 'tnak'; did you mean 'tank'?"},
      {20, 34, "pipe 'sixth' runs from node 'mid' to itself"}}},
};

// The diagnostics of loading `path` and setting up its simulation (the time-step plan, steady state
// and segments report what only shows then, as `surge check` does); fails the test when the file is
// accepted or throws anything else.
std::vector<surge::Diagnostic> diagnosticsOf(const std::string& path) {
  try {
    const surge::Simulation simulation(surge::loadNetworkFile(path));
  } catch (const surge::InputError& error) {
    return error.diagnostics();
  }
  ADD_FAILURE() << path << " was accepted (expected an InputError)";
  return {};
}

std::string listed(const std::vector<surge::Diagnostic>& diagnostics) {
  std::string text;
  for (const surge::Diagnostic& diagnostic : diagnostics) {
    text += "  " + surge::formatLocation(diagnostic.location) + ": " + diagnostic.message + "\n";
  }
  return text;
}

class InvalidInput : public ::testing::TestWithParam<InvalidCase> {};

TEST_P(InvalidInput, IsRejectedWithLocatedDiagnostics) {
  const InvalidCase& expected = GetParam();
  const std::string path = casePath(expected.file);
  const std::vector<surge::Diagnostic> diagnostics = diagnosticsOf(path);
  ASSERT_EQ(diagnostics.size(), expected.diagnostics.size()) << "got:\n" << listed(diagnostics);
  for (std::size_t i = 0; i < diagnostics.size(); ++i) {
    SCOPED_TRACE("diagnostic " + std::to_string(i + 1) + ": " + diagnostics[i].message);
    EXPECT_EQ(diagnostics[i].location.file, path);
    EXPECT_EQ(diagnostics[i].location.line, expected.diagnostics[i].line);
    EXPECT_EQ(diagnostics[i].location.column, expected.diagnostics[i].column);
    EXPECT_NE(diagnostics[i].message.find(expected.diagnostics[i].message), std::string::npos)
        << "expected the message to contain: " << expected.diagnostics[i].message;
  }
}

// Either "what is wrong (expected ...)" or "... must be ... (got ...)".
TEST_P(InvalidInput, EveryMessageSaysWhatWasExpected) {
  for (const surge::Diagnostic& diagnostic : diagnosticsOf(casePath(GetParam().file))) {
    const std::string& message = diagnostic.message;
    const bool statesExpectation = message.find("(expected ") != std::string::npos ||
                                   (message.find(" must ") != std::string::npos && message.find("(got ") != std::string::npos);
    EXPECT_TRUE(statesExpectation) << message;
  }
}

TEST_P(InvalidInput, FileStartsWithACommentSayingWhatIsWrong) {
  // The one file with no room for a comment must really be empty.
  if (GetParam().file == "empty_file.yaml") {
    EXPECT_EQ(fs::file_size(casePath(GetParam().file)), 0u);
    return;
  }
  std::ifstream file(casePath(GetParam().file));
  std::string firstLine;
  std::getline(file, firstLine);
  EXPECT_EQ(firstLine.rfind("# Bad", 0), 0u) << firstLine;
}

INSTANTIATE_TEST_SUITE_P(Cases, InvalidInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<InvalidCase>& info) {
                           return fs::path(info.param.file).stem().string();
                         });

TEST(InvalidInputCases, EveryCaseFileHasARowInTheTable) {
  std::set<std::string> listedFiles;
  for (const InvalidCase& row : kCases) EXPECT_TRUE(listedFiles.insert(row.file).second) << "listed twice: " << row.file;
  for (const fs::directory_entry& entry : fs::directory_iterator(sourcePath("tests/invalid/cases"))) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(listedFiles.count(name)) << name << " has no row in kCases";
  }
}

TEST(InvalidInputFile, MissingFileIsAnInputError) {
  const std::string path = casePath("no_such_network.yaml");
  const std::vector<surge::Diagnostic> diagnostics = diagnosticsOf(path);
  ASSERT_EQ(diagnostics.size(), 1u) << listed(diagnostics);
  EXPECT_EQ(diagnostics[0].location.file, path);
  EXPECT_EQ(diagnostics[0].location.line, 0);  // the whole file, not a place in it
  EXPECT_NE(diagnostics[0].message.find("no such file (expected"), std::string::npos) << diagnostics[0].message;
}

TEST(InvalidInputFile, DirectoryIsAnInputError) {
  const std::string path = sourcePath("tests/invalid/cases");
  const std::vector<surge::Diagnostic> diagnostics = diagnosticsOf(path);
  ASSERT_EQ(diagnostics.size(), 1u) << listed(diagnostics);
  EXPECT_EQ(diagnostics[0].location.line, 0);
  EXPECT_NE(diagnostics[0].message.find("this is a directory (expected a YAML network file)"), std::string::npos)
      << diagnostics[0].message;
}

TEST(InvalidInputFile, MultipleErrorsAreAllReportedInInputOrder) {
  const std::string path = casePath("multiple_errors.yaml");
  const std::vector<surge::Diagnostic> diagnostics = diagnosticsOf(path);
  EXPECT_EQ(diagnostics.size(), 5u) << listed(diagnostics);
  EXPECT_TRUE(std::is_sorted(diagnostics.begin(), diagnostics.end(), [](const auto& a, const auto& b) {
    return std::pair(a.location.line, a.location.column) < std::pair(b.location.line, b.location.column);
  })) << listed(diagnostics);
  // what() is the same list, one "file:line:col: error:" line each.
  try {
    // Setting the simulation up also reports what only the steady state shows, as `surge check` does.
    const surge::Simulation simulation(surge::loadNetworkFile(path));
  } catch (const surge::InputError& error) {
    const std::string text = error.what();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5) << text;
    EXPECT_EQ(text.rfind(path + ":13:5: error: unknown key 'hed'", 0), 0u) << text;
  }
}

TEST(InvalidInputText, DeepNestingIsAnInputErrorNotACrash) {
  const std::string yaml = "nodes: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  try {
    surge::loadNetworkText(yaml, "deep.yaml");
    FAIL() << "deeply nested text was accepted";
  } catch (const surge::InputError& error) {
    ASSERT_EQ(error.diagnostics().size(), 1u) << error.what();
    EXPECT_EQ(error.diagnostics()[0].location.line, 1);
    EXPECT_NE(error.diagnostics()[0].message.find("levels deep (expected"), std::string::npos) << error.what();
  }
}

TEST(InvalidInputText, NonScalarKeyIsReportedNotACrash) {
  try {
    surge::loadNetworkText("? [a, b]\n: 1\n", "key.yaml");
    FAIL() << "a list used as a key was accepted";
  } catch (const surge::InputError& error) {
    const auto& diagnostics = error.diagnostics();
    const auto found = std::find_if(diagnostics.begin(), diagnostics.end(), [](const surge::Diagnostic& diagnostic) {
      return diagnostic.message.find("a key in the network file must be a plain name (got a list") != std::string::npos;
    });
    ASSERT_NE(found, diagnostics.end()) << error.what();
    EXPECT_EQ(found->location.line, 1);
    EXPECT_EQ(found->location.column, 3);
  }
}

// --- The command line -------------------------------------------------------------------------

struct CommandResult {
  int exitStatus = -1;
  std::string standardError;
};

std::string quoted(const std::string& word) { return "'" + word + "'"; }

// Runs `surge <arguments>` through the shell, keeping standard error and dropping standard output.
// `shellPrefix`: shell commands run first, in the same shell (e.g. a ulimit).
CommandResult runSurge(const std::string& arguments, const std::string& shellPrefix = "") {
  const std::string command = shellPrefix + quoted(SURGE_BINARY) + " " + arguments + " 2>&1 1>/dev/null";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "cannot run " << command;
    return result;
  }
  std::array<char, 4096> buffer{};
  while (const std::size_t count = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
    result.standardError.append(buffer.data(), count);
  }
  const int status = pclose(pipe);
  result.exitStatus = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// A fresh, empty directory under the system temporary directory, removed afterwards.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& label) {
    path_ = fs::temp_directory_path() / ("surge_invalid_" + label + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(InvalidInputCommandLine, CheckExitsOneWithLocatedErrors) {
  const std::string path = casePath("multiple_errors.yaml");
  const CommandResult result = runSurge("check " + quoted(path));
  EXPECT_EQ(result.exitStatus, 1) << result.standardError;
  EXPECT_NE(result.standardError.find(path + ":13:5: error: "), std::string::npos) << result.standardError;
  EXPECT_NE(result.standardError.find(path + ":28:15: error: "), std::string::npos) << result.standardError;
}

TEST(InvalidInputCommandLine, CheckReportsEveryBadFileAndExitsOne) {
  const std::string good = sourcePath("networks/martins2016_test1.yaml");
  const std::string bad = casePath("unknown_key.yaml");
  const CommandResult result = runSurge("check " + quoted(bad) + " " + quoted(good) + " " + quoted(casePath("self_loop.yaml")));
  EXPECT_EQ(result.exitStatus, 1) << result.standardError;
  EXPECT_NE(result.standardError.find(bad + ":18:5: error: unknown key 'lenght'"), std::string::npos) << result.standardError;
  EXPECT_NE(result.standardError.find(casePath("self_loop.yaml") + ":25:9: error: "), std::string::npos)
      << result.standardError;
}

TEST(InvalidInputCommandLine, CheckOfAMissingFileExitsOne) {
  const std::string path = casePath("no_such_network.yaml");
  const CommandResult result = runSurge("check " + quoted(path));
  EXPECT_EQ(result.exitStatus, 1) << result.standardError;
  EXPECT_NE(result.standardError.find(path + ": error: no such file"), std::string::npos) << result.standardError;
}

TEST(InvalidInputCommandLine, RunOfABadFileExitsOneAndWritesNothing) {
  for (const std::string file : {"wrong_type.yaml", "undefined_node.yaml", "yaml_syntax_error.yaml"}) {
    SCOPED_TRACE(file);
    const TemporaryDirectory out("run_" + fs::path(file).stem().string());
    const std::string path = casePath(file);
    const CommandResult result = runSurge("run " + quoted(path) + " --quiet --out " + quoted(out.path().string()));
    EXPECT_EQ(result.exitStatus, 1) << result.standardError;
    EXPECT_NE(result.standardError.find(path + ":"), std::string::npos) << result.standardError;
    EXPECT_NE(result.standardError.find(": error: "), std::string::npos) << result.standardError;
    EXPECT_FALSE(fs::exists(out.path() / "results.h5"));
    EXPECT_FALSE(fs::exists(out.path() / "summary.json"));
    EXPECT_TRUE(fs::is_empty(out.path())) << "the failed run wrote into " << out.path();
  }
}

// The control for the two tests above: the same command on a good network does write both files,
// so "nothing written" is not just a wrong --out.
TEST(InvalidInputCommandLine, RunOfAGoodFileWritesItsOutputs) {
  const TemporaryDirectory out("run_good");
  const CommandResult result =
      runSurge("run " + quoted(sourcePath("networks/martins2016_test1.yaml")) + " --quiet --out " + quoted(out.path().string()));
  EXPECT_EQ(result.exitStatus, 0) << result.standardError;
  EXPECT_TRUE(fs::exists(out.path() / "results.h5"));
  EXPECT_TRUE(fs::exists(out.path() / "summary.json"));
}

// An output that cannot be written during the run is exit 4 with the system's reason, and nothing is
// left behind: here a file-size limit of 256 KB (`ulimit -f`, SIGXFSZ ignored so that writes fail
// with EFBIG as on a full disk). The limit stops HDF5's own writes while results.h5 is made: HDF5
// 1.10 can then not close the file, and its termination at exit used to crash (exit by signal 11)
// after the error was reported. The rig sampled at every step (8 MB of series) on one thread, and the
// 182-pipe grid on every hardware thread (`--threads 0`): the file is made on its own thread while
// either steps (the run's thread makes it only where no thread can be had, which the library's
// FileWork::onRunThread tests in streamed_results_test.cpp).
TEST(InvalidInputCommandLine, AnUnwritableResultsFileExitsFourAndLeavesNothing) {
  const std::vector<std::pair<std::string, std::string>> runs{
      {"networks/martins2016_test1.yaml", " --sampling-interval 1e-9 --threads 1"},
      {"networks/large/grid_10x10.yaml", " --threads 0"}};
  for (const auto& [network, options] : runs) {
    SCOPED_TRACE(network + options);
    const TemporaryDirectory parent("run_file_size");
    const fs::path out = parent.path() / "out";
    const CommandResult result = runSurge(
        "run " + quoted(sourcePath(network)) + " --quiet" + options + " --out " + quoted(out.string()),
        "ulimit -f 256; trap '' XFSZ; ");
    EXPECT_EQ(result.exitStatus, 4) << result.standardError;
    EXPECT_NE(result.standardError.find("cannot write " + (out / "results.h5").string()), std::string::npos) << result.standardError;
    EXPECT_NE(result.standardError.find(std::strerror(EFBIG)), std::string::npos) << result.standardError;
    EXPECT_EQ(result.standardError.find("H5F"), std::string::npos) << "HDF5 printed: " << result.standardError;
    EXPECT_FALSE(fs::exists(out)) << "the failed run left " << out;
  }
}

// The same file that cannot be made (a 1 KB limit), on a run that diverges before the file's thread
// reports it: the numerical failure is the error (exit 3), or the file's when it comes first
// (exit 4); never a crash at exit, which HDF5 1.10's termination caused on the file it could not
// close in some of these runs. Five runs, as which comes first varies.
TEST(InvalidInputCommandLine, ADivergingRunWhoseFileCannotBeMadeExitsWithoutACrash) {
  const TemporaryDirectory parent("run_diverging_file_size");
  const fs::path network = parent.path() / "diverging.yaml";
  std::ofstream(network) << surge::testing::kDivergingNetwork;
  for (int run = 0; run < 5; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const fs::path out = parent.path() / "out";
    const CommandResult result = runSurge("run " + quoted(network.string()) + " --quiet --out " + quoted(out.string()),
                                          "ulimit -f 1; trap '' XFSZ; ");
    EXPECT_TRUE(result.exitStatus == 3 || result.exitStatus == 4) << "exit " << result.exitStatus << ": " << result.standardError;
    EXPECT_NE(result.standardError.find("surge: error: "), std::string::npos) << result.standardError;
    EXPECT_FALSE(fs::exists(out)) << "the failed run left " << out;
  }
}

// A sampling interval must be a positive number of seconds: a usage error (exit 2) naming the option.
TEST(InvalidInputCommandLine, NonPositiveSamplingIntervalIsAUsageError) {
  for (const char* value : {"0", "-1e-3", "often"}) {
    const TemporaryDirectory out("run_sampling");
    const CommandResult result = runSurge("run " + quoted(sourcePath("networks/martins2016_test1.yaml")) +
                                          " --quiet --sampling-interval " + value + " --out " + quoted(out.path().string()));
    EXPECT_EQ(result.exitStatus, 2) << value << ": " << result.standardError;
    EXPECT_NE(result.standardError.find("--sampling-interval"), std::string::npos) << result.standardError;
    EXPECT_FALSE(fs::exists(out.path() / "results.h5"));
  }
}

// `surge run` of the case `name` into a directory that does not exist yet: exit 1 with an error
// that starts `path:where error: ` + `what`, and no directory left behind.
void expectRunFailsAndLeavesNoDirectory(const std::string& name, const std::string& where, const std::string& what) {
  const TemporaryDirectory parent("run_" + name);
  const fs::path out = parent.path() / "out";
  const std::string path = casePath(name);
  const CommandResult result = runSurge("run " + quoted(path) + " --quiet --out " + quoted(out.string()));
  EXPECT_EQ(result.exitStatus, 1) << result.standardError;
  EXPECT_NE(result.standardError.find(path + ":" + where + " error: " + what), std::string::npos) << result.standardError;
  EXPECT_FALSE(fs::exists(out));
}

// A network that loads but cannot be set up (here its steady state: the inline valve would need
// flow uphill) fails after `surge run` has started results.h5 on its own thread: exit 1 with the
// error, and neither the file nor the directory it created is left.
TEST(InvalidInputCommandLine, RunOfANetworkThatCannotBeSetUpExitsOneAndLeavesNothing) {
  expectRunFailsAndLeavesNoDirectory("inline_valve_flow_uphill.yaml", "8:5:", "inline valve 'valve'");
}

TEST(InvalidInputCommandLine, RunOfABadFileDoesNotCreateTheOutputDirectory) {
  expectRunFailsAndLeavesNoDirectory("multiple_errors.yaml", "13:5:", "");
}

}  // namespace
