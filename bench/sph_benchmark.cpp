// SPH segment step in ns per particle-step, per integrator, with fixed end states (isolates the
// particle update, like the MOC interior benchmark). Run with
//   build/bench/surge_benchmarks --benchmark_filter=Sph --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "friction/pipe_friction.hpp"
#include "segment/sph_segment.hpp"

namespace surge {
namespace {

// The seed's rig: c = 1250 m/s, d = 0.02 m, L = 15.22 m, Cr = 0.994.
void sphStep(benchmark::State& state, SphIntegrator integrator, bool friction) {
  const int reaches = static_cast<int>(state.range(0));
  const double length = 15.22, waveSpeed = 1250.0, gravity = 9.806;
  const double area = std::numbers::pi * 0.02 * 0.02 / 4.0;
  SphSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.dx = length / reaches;
  parameters.dt = 0.994 * parameters.dx / waveSpeed;
  parameters.waveSpeed = waveSpeed;
  parameters.area = area;
  parameters.gravity = gravity;
  parameters.impedance = waveSpeed / (gravity * area);
  parameters.settings.integrator = integrator;
  // Forward Euler is unstable near Courant 1 (docs/sph.md); its cost is still measured, as the seed ran it.
  parameters.settings.force = integrator == SphIntegrator::forward_euler;
  if (friction) {
    parameters.steadyFriction.kind = SteadyFrictionKind::frozen;
    parameters.steadyFriction.frozen.quadratic = 1.0e5;
  }
  SphSegment segment(parameters, nullptr, 46.14, 46.0, 7.17e-5);
  EndState start{46.14, -7.17e-5}, end{46.0, 7.17e-5};
  for (auto _ : state) {
    segment.advance(start, end);
    benchmark::DoNotOptimize(segment.heads().data());
  }
  const double particleSteps = static_cast<double>(state.iterations()) * (reaches - 1);
  // Seconds per interior particle-step with an SI prefix: "2.1n" is 2.1 ns.
  state.counters["time_per_particle_step"] =
      benchmark::Counter(particleSteps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SphSymplecticEulerFrictionless(benchmark::State& state) { sphStep(state, SphIntegrator::symplectic_euler, false); }
void BM_SphSymplecticEulerSteadyFriction(benchmark::State& state) { sphStep(state, SphIntegrator::symplectic_euler, true); }
void BM_SphSspRk3Frictionless(benchmark::State& state) { sphStep(state, SphIntegrator::ssp_rk3, false); }
void BM_SphForwardEulerFrictionless(benchmark::State& state) { sphStep(state, SphIntegrator::forward_euler, false); }
BENCHMARK(BM_SphSymplecticEulerFrictionless)->Arg(761)->Arg(10000);
BENCHMARK(BM_SphSymplecticEulerSteadyFriction)->Arg(761)->Arg(10000);
BENCHMARK(BM_SphSspRk3Frictionless)->Arg(761)->Arg(10000);
BENCHMARK(BM_SphForwardEulerFrictionless)->Arg(761)->Arg(10000);

// Every friction model on an SPH pipe of the seed's rig (symplectic Euler, Δx = 0.02 m), built as the
// simulation builds it, with ends alternating between two states so that the flow keeps changing.
void runSphFriction(benchmark::State& state, int modelIndex, int reaches, bool stretches) {
  const FrictionModel models[] = {FrictionModel::none,        FrictionModel::steady,     FrictionModel::quasi_steady,
                                  FrictionModel::zielke,      FrictionModel::vardy_brown, FrictionModel::vardy_seed,
                                  FrictionModel::iab};
  const FrictionModel model = models[modelIndex];
  PipeDefinition pipe;
  pipe.diameter = 0.020;
  pipe.roughness = 1e-3;
  pipe.waveSpeed = 1250.0;
  pipe.length = 0.02 * reaches;
  FrictionDefinition friction;
  friction.model = model;
  const FluidDefinition fluid;
  const double dx = pipe.length / reaches, dt = 0.994 * dx / pipe.waveSpeed, flow = 7.17e-5;
  const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
  FrictionTableCache tables;
  PipeFriction built = buildPipeFriction(pipe, friction, fluid, {dx, dt, pipe.waveSpeed, 1.0, reaches + 1}, flow, tables);
  SphSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.dx = dx;
  parameters.dt = dt;
  parameters.waveSpeed = pipe.waveSpeed;
  parameters.area = area;
  parameters.gravity = fluid.gravity;
  parameters.impedance = pipe.waveSpeed / (fluid.gravity * area);
  parameters.steadyFriction = built.steady;
  parameters.stretches = stretches;
  SphSegment segment(parameters, std::move(built.unsteady), 46.14, 46.0, flow);
  const EndState start{46.14, -flow}, ends[2] = {{46.0, flow}, {60.0, 0.5 * flow}};
  long step = 0;
  for (auto _ : state) {
    segment.advance(start, ends[(step++ / 100) % 2]);
    benchmark::DoNotOptimize(segment.heads().data());
  }
  state.counters["time_per_particle_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * (reaches - 1),
                                                                benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(frictionName(model)) + ", " + std::to_string(built.info.weightingTerms) + " terms");
}
void sphFriction(benchmark::State& state) { runSphFriction(state, static_cast<int>(state.range(0)), 761, true); }
BENCHMARK(sphFriction)->Name("BM_SphFriction")->DenseRange(0, 6)->ArgName("model");

// The same step in stretches (SphSegment::symplecticEulerInStretches) and as one pass of each stage
// over the whole pipe, in one binary: quasi-steady λ alone, Zielke, Vardy–Brown.
void sphStretches(benchmark::State& state) {
  runSphFriction(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
}
BENCHMARK(sphStretches)->Name("BM_SphStretches")->ArgsProduct({{2, 3, 4}, {761, 10000}, {0, 1}})->ArgNames({"model", "reaches", "stretches"});

}  // namespace
}  // namespace surge
