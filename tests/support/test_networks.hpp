// Helpers for tests: networks from YAML text, and running them.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "surge/loader.hpp"
#include "surge/simulation.hpp"

namespace surge::testing {

inline std::string sourcePath(const std::string& relative) { return std::string(SURGE_SOURCE_DIR) + "/" + relative; }

// A network that diverges on purpose: the seed's forward-Euler SPH, forced past its stability check
// (stopped by the failure check; failure_detection_test.cpp, invalid_input_test.cpp).
inline constexpr const char* kDivergingNetwork = R"(# Diverges on purpose: the seed's forward-Euler SPH, forced past its stability check.
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 1.0, time_step: {courant: 0.994}}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: valve, type: end_valve, initial_flow: 0.003926990816987241, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: seed_pipe, from: reservoir, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0,
     solver: sph, sph: {integrator: forward_euler, force: true}}
)";

inline NetworkDefinition networkFromText(const std::string& yaml) { return loadNetworkText(yaml, "test.yaml"); }

// Every network file shipped in networks/ (recursively), sorted, for tests that cover them all.
inline std::vector<std::string> shippedNetworkFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(sourcePath("networks"))) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A GoogleTest parameter name from a network file: its stem with non-alphanumerics as '_'.
inline std::string networkTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = std::filesystem::path(info.param).stem().string();
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
}

inline double pipeArea(const PipeDefinition& pipe) { return std::numbers::pi * pipe.diameter * pipe.diameter / 4.0; }

// Wave energy of pipe p relative to rest at `referenceHead`, per unit ρA/2 (elastic plus kinetic;
// physics.md §7.5 prints g H'²/c², which lacks a factor g):
// E = ∫ ((g/c)² (H − H_R)² + U²) dx, trapezoid over the grid points, c the wave speed the grid uses.
inline double waveEnergy(const Simulation& simulation, int pipe, double referenceHead) {
  const PipeDefinition& definition = simulation.network().pipes[pipe];
  const PipeGrid& grid = simulation.plan().pipes[pipe];
  const double g = simulation.network().fluid.gravity, area = pipeArea(definition);
  const std::span<const double> H = simulation.pipeHeads(pipe);
  const std::span<const double> Q = simulation.pipeFlows(pipe);
  double energy = 0.0;
  for (std::size_t i = 0; i < H.size(); ++i) {
    const double weight = (i == 0 || i + 1 == H.size()) ? 0.5 : 1.0;
    const double elastic = g / grid.waveSpeed * (H[i] - referenceHead), velocity = Q[i] / area;
    energy += weight * grid.dx * (elastic * elastic + velocity * velocity);
  }
  return energy;
}

// Index of a node or pipe by name in a recording's arrays.
inline int nodeOf(const Simulation& simulation, const std::string& name) {
  const int index = simulation.nodeIndex(name);
  if (index < 0) throw std::runtime_error("no node " + name);
  return index;
}

}  // namespace surge::testing
