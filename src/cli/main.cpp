// The `surge` command line: run, check, study and compare network files (docs/cli.md).
// Exit codes: 0 success, 1 bad input, 2 usage error, 3 numerical failure, 4 cannot write output.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/progress.hpp"
#include "cli/regress_command.hpp"
#include "cli/study_commands.hpp"
#include "segment/moc_interior_kernel.hpp"
#include "surge/loader.hpp"
#include "surge/results_writer.hpp"
#include "surge/simulation.hpp"
#include "util/stopwatch.hpp"

namespace {

constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNumerical = 3;
constexpr int kExitOutput = 4;
constexpr int kExitInternal = 5;

const char* kDescription =
    "surge: hydraulic transients (water hammer) in pipe networks.\n"
    "\n"
    "A network of reservoirs, pipes, junctions, dead ends and valves is read from a YAML file\n"
    "(docs/yaml-reference.md). It starts from its steady state and a valve maneuver drives the\n"
    "transient. Each pipe is solved by the method of characteristics (moc) or corrected SPH (sph),\n"
    "mixed freely in one network. SI units throughout.\n"
    "\n"
    "Examples:\n"
    "  surge check networks/martins2016_test1.yaml\n"
    "  surge run networks/martins2016_test1.yaml --out out/test1\n"
    "  surge run networks/martins2016_test1.yaml --friction none --dx 0.01 --duration 0.5\n"
    "  surge run networks/martins2016_test1.yaml --solver sph --friction vardy_brown --dx 0.01\n"
    "  surge study networks/martins2016_test1.yaml --friction none,steady --out out/study1\n"
    "  surge compare networks/mixed_moc_sph_series.yaml --solvers file,moc --out out/compare\n"
    "  surge regress compare networks/*.yaml networks/large/*.yaml --golden tests/golden/networks\n"
    "  /usr/bin/python3 scripts/plot_heads.py out/test1/results.h5 --node valve --out out/test1/valve_head.png\n"
    "\n"
    "Exit codes: 0 success, 1 bad input (file:line:col: error: ...), 2 usage error,\n"
    "3 numerical failure (names the node and time), 4 output cannot be written.";

template <class Enum>
CLI::Option* addChoice(CLI::App& command, const std::string& flag, std::optional<Enum>& target,
                       std::optional<Enum> (*fromName)(const std::string&), const std::vector<std::string>& names,
                       const std::string& help) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : "|") + name;
  return command
      .add_option_function<std::string>(
          flag,
          [&target, fromName, list](const std::string& word) {
            target = fromName(word);
            if (!target) throw CLI::ValidationError("unknown name '" + word + "' (expected one of " + list + ")");
          },
          help + " (" + list + ")")
      ->type_name("NAME");
}

int runCommandLine(int argc, char** argv) {
  CLI::App app{kDescription, "surge"};
  app.set_version_flag("--version", std::string("surge ") + SURGE_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'surge COMMAND --help' for the options of a command.\nEnvironment: SURGE_MOC_KERNEL=baseline|avx2|avx512 runs that version of the MOC kernel and of the convolution friction update (docs/cli.md).");

  std::string runFile, outDirectory = "out";
  surge::RunOverrides overrides;
  bool quiet = false;
  int threads = 1;
  CLI::App* run = app.add_subcommand("run", "Simulate a network and write DIR/results.h5 and DIR/summary.json");
  run->add_option("network", runFile, "Network file (YAML)")->required()->type_name("NETWORK.yaml");
  run->add_option("--out,-o", outDirectory, "Output directory, created when missing")->capture_default_str()->type_name("DIR");
  addChoice<surge::SolverKind>(*run, "--solver", overrides.solver, surge::solverFromName, surge::knownSolverNames(),
                               "Segment solver for every pipe");
  addChoice<surge::FrictionModel>(*run, "--friction", overrides.friction, surge::frictionFromName,
                                  surge::knownFrictionNames(), "Friction model for every pipe");
  run->add_option_function<double>(
         "--dx", [&](double dx) { overrides.dx = dx; }, "Grid spacing in m for every pipe (replaces dx/reaches)")
      ->check(CLI::PositiveNumber)
      ->type_name("M");
  run->add_option_function<double>(
         "--duration", [&](double duration) { overrides.duration = duration; }, "Simulated time in s")
      ->check(CLI::PositiveNumber)
      ->type_name("S");
  run->add_option_function<double>(
         "--sampling-interval", [&](double interval) { overrides.samplingInterval = interval; },
         "Interval in s of the time series (/time, node heads, pipe ends, probes); below the time step: every step")
      ->check(CLI::PositiveNumber)
      ->type_name("S");
  run->add_flag("--record-all", overrides.recordAll,
                "Record head and flow at every grid point of every pipe at every step (profiles of every pipe), streamed to results.h5");
  run->add_option("--threads,-j", threads,
                  "Threads for the stages over pipes and nodes (0: one per hardware thread); results are "
                  "bitwise the same for any count")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024))
      ->type_name("N");
  run->add_flag("--quiet,-q", quiet, "No progress bar and no summary on the terminal");
  run->footer(
      "Writes results.h5 (HDF5: /time, /nodes/<name>/head, /pipes/<name>/{flow,head}_{start,end}, probes,\n"
      "profiles and envelopes, each dataset with a `units` attribute) and summary.json (peaks, time step,\n"
      "per-pipe grid and wave-speed adjustment). results.h5 is streamed during the run, so memory does not grow\n"
      "with the duration. Nothing is left behind when the run fails.");

  std::vector<std::string> checkFiles;
  CLI::App* check = app.add_subcommand("check", "Validate network files without running them");
  check->add_option("networks", checkFiles, "Network files (YAML)")->required()->type_name("NETWORK.yaml...");
  check->footer("Prints every problem as file:line:col: error: what is wrong (what was expected); exit 1 if any.");

  surge::cli::StudyCommand study;
  surge::cli::addStudyCommand(app, study);
  surge::cli::CompareCommand compare;
  surge::cli::addCompareCommand(app, compare);
  surge::cli::RegressCommand regress;
  surge::cli::addRegressCommand(app, regress);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : kExitUsage;
  }

  // A kernel version forced through the environment must exist, or every run would silently test
  // another one (docs/cli.md, "Environment").
  if (const std::string problem = surge::instructionSetRequestProblem(); !problem.empty()) {
    std::cerr << "surge: error: " << problem << "\n";
    return kExitUsage;
  }

  if (*study.command) return surge::cli::runStudyCommand(study);
  if (*compare.command) return surge::cli::runCompareCommand(compare);
  if (*regress.command) return surge::cli::runRegressCommand(regress);

  if (*check) {
    int status = 0;
    for (const std::string& file : checkFiles) {
      try {
        const surge::NetworkDefinition network = surge::loadNetworkFile(file);
        // Setting the network up plans Δt, solves the steady state and builds every segment, so
        // `check` also reports what only shows then (no steady state, SPH stability limits).
        const surge::Simulation simulation(network);
        std::cout << file << ": ok (" << network.nodes.size() << " nodes, " << network.pipes.size() << " pipes, "
                  << simulation.plan().steps << " steps of " << simulation.plan().dt << " s)\n";
      } catch (const surge::InputError& error) {
        std::cerr << error.what();
        status = kExitBadInput;
      }
    }
    return status;
  }

  try {
    surge::Stopwatch loading;
    surge::NetworkDefinition network = surge::loadNetworkFile(runFile);
    surge::applyOverrides(network, overrides);
    surge::validateNetwork(network);
    const double loadSeconds = loading.seconds();
    // results.h5 is streamed while the run steps, so memory stays proportional to the network; it
    // is removed again if the run fails (docs/cli.md, "Output files"). It is started first, so that
    // its file is made on its own thread while the simulation solves its steady state and builds
    // its segments.
    surge::StreamedRunOutputs outputs(network, outDirectory);
    surge::Simulation simulation(std::move(network));
    simulation.noteStageSeconds("load", loadSeconds);
    simulation.setThreads(threads);
    outputs.attach(simulation);
    surge::ProgressBar progress(!quiet && surge::standardErrorIsTerminal());
    simulation.run(progress.callback());
    progress.finish();
    outputs.commit();
    if (!quiet) {
      std::cout << surge::summaryText(simulation);
      std::cout << "  wrote " << (std::filesystem::path(outDirectory) / "results.h5").string() << " and "
                << (std::filesystem::path(outDirectory) / "summary.json").string() << "\n";
    }
  } catch (const surge::InputError& error) {
    std::cerr << error.what();
    return kExitBadInput;
  } catch (const surge::NumericalFailure& error) {
    std::cerr << "surge: error: " << error.what() << "\n";
    return kExitNumerical;
  } catch (const surge::OutputError& error) {
    std::cerr << "surge: error: " << error.what() << "\n";
    return kExitOutput;
  } catch (const std::exception& error) {
    // Out of memory, no thread to be had, a broken invariant: caught so that the outputs started
    // above are removed as the stack unwinds (an uncaught exception need not unwind it).
    std::cerr << "surge: internal error: " << error.what() << "\n";
    return kExitInternal;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int status = runCommandLine(argc, argv);
  // When one of HDF5's own writes failed (a full disk while a results.h5 was made or closed), HDF5
  // 1.10 cannot close that file, and its termination at exit then crashes on it: a segmentation
  // fault instead of this exit status, after the error was reported (also when the run failed
  // first, e.g. numerically, and the file's failure was never reported). The outputs are removed
  // by then, so the process ends without the exit handlers.
  if (surge::resultsFileLeftOpen()) {
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(status);
  }
  return status;
}
