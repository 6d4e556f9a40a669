// Reading a network file: YAML text → NetworkDefinition, with every problem located.
#pragma once

#include <string>

#include "surge/network_definition.hpp"

namespace surge {

// Reads and parses a network file. Throws InputError (all problems at once) on bad input,
// including a missing or unreadable file. The result has also passed validateNetwork().
NetworkDefinition loadNetworkFile(const std::string& path);

// The same from text already in memory; `sourceName` is used in messages.
NetworkDefinition loadNetworkText(const std::string& text, const std::string& sourceName);

// Graph and physics checks on a definition (also after overrides): undefined or duplicate names,
// self-loops, disconnected parts, no head-fixing node, non-positive sizes. Throws InputError.
void validateNetwork(const NetworkDefinition& network);

// Command-line overrides applied to every pipe.
struct RunOverrides {
  std::optional<SolverKind> solver;
  std::optional<double> dx;
  std::optional<FrictionModel> friction;
  std::optional<double> duration;
  // Full histories: head and flow at every grid point of every pipe at every step (profiles of
  // every pipe, interval one step); the series keep the file's sampling interval.
  bool recordAll = false;
  std::optional<double> samplingInterval;  // s: outputs.sampling_interval of the series; below Δt, every step
};
void applyOverrides(NetworkDefinition& network, const RunOverrides& overrides);

// Closest candidate by edit distance, for "did you mean" hints; empty when nothing is close.
std::string closestName(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace surge
