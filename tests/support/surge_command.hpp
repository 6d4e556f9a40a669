// Running the `surge` executable from a test: its exit code and everything it printed.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace surge::testing {

struct SurgeCommandResult {
  int exitCode = -1;
  std::string output;  // standard output and standard error together
};

// `environment` is prefixed to the command line as shell assignments (e.g. "SURGE_MOC_KERNEL=baseline");
// the output is captured in `capture`.
inline SurgeCommandResult runSurgeCommand(const std::string& environment, const std::string& arguments,
                                          const std::filesystem::path& capture) {
  const std::string command =
      environment + " " + std::string(SURGE_BINARY) + " " + arguments + " > '" + capture.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  SurgeCommandResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream file(capture);
  std::ostringstream text;
  text << file.rdbuf();
  result.output = text.str();
  return result;
}

}  // namespace surge::testing
