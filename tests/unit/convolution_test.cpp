// The exponential-sum recursion of convolution friction against the convolution itself
// (physics.md §3.1): per update form, on prescribed velocity histories.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <vector>

#include "friction/direct_convolution.hpp"
#include "friction/unsteady_friction.hpp"
#include "surge/weighting.hpp"
#include "util/instruction_set.hpp"

namespace surge {
namespace {

// One grid point, flows read as velocities (lossPerFlow = 1), so headLoss() = Σ_k y_k.
double recursionAfter(const ExponentialSum& set, ConvolutionUpdate form, double step, int steps,
                      double (*velocity)(double)) {
  ConvolutionFriction friction(set, form, step, 1, 1.0);
  double old = velocity(0.0);
  for (int n = 1; n <= steps; ++n) {
    const double now = velocity(n * step);
    friction.update(&now, &old);
    old = now;
  }
  return friction.headLoss()[0];
}

constexpr double kFrequency = 2000.0;  // rad per unit τ: a period of 3e-3 in τ, 1.6e4 steps of the seed's rig
double sineVelocity(double tau) { return std::sin(kFrequency * tau); }

// ∫_0^τ U'(u) Σ m_k e^(−n_k (τ − u)) du for U = sin(ω u), in closed form.
double exactConvolutionOfSine(const ExponentialSum& set, double tau) {
  const double w = kFrequency;
  double sum = 0.0;
  for (std::size_t k = 0; k < set.weights.size(); ++k) {
    const double a = set.exponents[k];
    sum += set.weights[k] * w * (a * std::cos(w * tau) + w * std::sin(w * tau) - a * std::exp(-a * tau)) / (a * a + w * w);
  }
  return sum;
}

TEST(Convolution, ExactLinearFormEqualsTheDirectConvolutionOfTheSameSum) {
  // For a velocity linear within each step both evaluate the same sum, so they agree to round-off on
  // any history, here a random one.
  const ExponentialSum set = *zielkeWeightingSet("surge14");
  const double step = 1.6e-7;  // Δτ of the seed's rig
  const int steps = 3000;
  ConvolutionFriction recursion(set, ConvolutionUpdate::exact_linear, step, 1, 1.0);
  auto average = [&set](double a, double b) {
    double sum = 0.0;  // (1/(b − a)) ∫_a^b Σ m e^(−nτ) dτ
    for (std::size_t k = 0; k < set.weights.size(); ++k) {
      const double n = set.exponents[k];
      sum += set.weights[k] * std::exp(-n * a) * -std::expm1(-n * (b - a)) / (n * (b - a));
    }
    return sum;
  };
  DirectConvolutionFriction direct(average, step, 1, 1.0, steps);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> velocity(-1.0, 1.0);
  double old = 0.0, worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    const double now = velocity(random);
    recursion.update(&now, &old);
    direct.update(&now, &old);
    old = now;
    worst = std::max(worst, std::abs(recursion.headLoss()[0] - direct.headLoss()[0]) / (1.0 + std::abs(direct.headLoss()[0])));
  }
  EXPECT_LT(worst, 1e-11);  // 3000 terms of size ≤ 4660 accumulated in double precision
}

TEST(Convolution, UpdateFormsConvergeToTheConvolutionWithTheirOrders) {
  // U = sin(ωτ) over [0, 5e-3]; kagawa's exponents reach 3.5e5, so the stiff terms have nΔτ from 35
  // down to 0.5 over the refinements: the regime where the forms differ. Measured (docs/friction.md):
  // trikha is first order and 100–300× worse than exact_linear; vitkovsky and exact_linear second
  // order once nΔτ < 1 for every term; exact_linear is the most accurate at every step size.
  const ExponentialSum set = *zielkeWeightingSet("kagawa");
  const double end = 5e-3;
  const double exact = exactConvolutionOfSine(set, end);
  const std::vector<int> refinements = {50, 100, 200, 400, 800, 1600, 3200};
  std::map<ConvolutionUpdate, std::vector<double>> errors;
  for (ConvolutionUpdate form : {ConvolutionUpdate::trikha, ConvolutionUpdate::vitkovsky, ConvolutionUpdate::exact_linear}) {
    for (int steps : refinements) {
      errors[form].push_back(std::abs(recursionAfter(set, form, end / steps, steps, sineVelocity) - exact) / std::abs(exact));
    }
  }
  for (std::size_t i = 0; i < refinements.size(); ++i) {
    EXPECT_LT(errors[ConvolutionUpdate::exact_linear][i], errors[ConvolutionUpdate::vitkovsky][i]) << refinements[i];
    EXPECT_LT(errors[ConvolutionUpdate::vitkovsky][i], errors[ConvolutionUpdate::trikha][i]) << refinements[i];
  }
  auto finestOrder = [&](ConvolutionUpdate form) {
    const std::vector<double>& e = errors[form];
    return std::log2(e[e.size() - 2] / e.back());
  };
  EXPECT_NEAR(finestOrder(ConvolutionUpdate::trikha), 1.0, 0.2);
  EXPECT_NEAR(finestOrder(ConvolutionUpdate::vitkovsky), 2.0, 0.2);
  EXPECT_NEAR(finestOrder(ConvolutionUpdate::exact_linear), 2.0, 0.2);
  EXPECT_LT(errors[ConvolutionUpdate::exact_linear].back(), 1e-5);
  for (auto& [form, e] : errors) {
    RecordProperty(std::string(convolutionUpdateName(form)) + "_finest_error", std::to_string(e.back()));
    RecordProperty(std::string(convolutionUpdateName(form)) + "_order", std::to_string(finestOrder(form)));
  }
}

// The sine history convolved with Zielke's exact W (direct) against each set with the exact_linear
// form, at the same steps: the error follows each set's accuracy on [Δτ, τ_end].
std::map<std::string, double> setErrorsAgainstExactZielke(int steps) {
  const double end = 5e-3, step = end / steps;
  DirectConvolutionFriction reference(zielkeWeightingAverage, step, 1, 1.0, steps);
  double old = 0.0;
  for (int n = 1; n <= steps; ++n) {
    const double now = sineVelocity(n * step);
    reference.update(&now, &old);
    old = now;
  }
  const double exact = reference.headLoss()[0];
  std::map<std::string, double> error;
  for (const std::string& name : zielkeWeightingSetNames()) {
    const double value = recursionAfter(*zielkeWeightingSet(name), ConvolutionUpdate::exact_linear, step, steps, sineVelocity);
    error[name] = std::abs(value - exact) / std::abs(exact);
  }
  return error;
}

TEST(Convolution, ExponentialSumsAgainstTheExactZielkeConvolution) {
  // A history varying on τ ≈ 1/ω = 5e-4 weighs the newest lags most, where W ~ 1/(2√(πτ)). The
  // convolution is a positive-weighted mean of W, so a set within ε of W on all lags that matter
  // gives J within ε: surge14 (0.2 % down to τ = 1e-8) does; the 10-term sets, accurate only from
  // τ = 1e-5, miss part of the singular weight below it (measured 3.2–3.4 %, docs/friction.md), and
  // Trikha's 3 terms are ~30 % off. The step hardly matters: the error is the set's, not the update's.
  for (int steps : {500, 3200}) {  // Δτ = 1e-5 and 1.6e-6
    std::map<std::string, double> error = setErrorsAgainstExactZielke(steps);
    EXPECT_LT(error["surge14"], 0.002) << steps;
    for (const char* name : {"kagawa", "vitkovsky"}) {
      EXPECT_GT(error[name], 10 * error["surge14"]) << name << " " << steps;
      EXPECT_LT(error[name], 0.05) << name << " " << steps;
    }
    EXPECT_GT(error["trikha"], 0.2) << steps;
    for (auto& [name, value] : error) RecordProperty(name + "_error_steps_" + std::to_string(steps), std::to_string(value));
  }
}


// The update's versions (the state kept as z_k = y_k / b_k, updated by a multiply and an add, summed
// with multiply-adds), on pipes of
// 1 to 40 points (every remainder of the 16- and 32-point blocks, with 0 and 1 blocks, and so every
// number of 4- and 8-point blocks after them) and the rig's 762, over random flow histories, at the rig's Δτ (a_k from 0.95 to 1) and at a stiff one (Δτ = 1e-4,
// nΔτ up to 35: a_k down to 6e-16).
//  * Bit for bit against the same update written out per point in plain double, in the same term
//    order: z_k by a multiply and an add in every version, the sum fused (std::fma) in the versions
//    that fuse and a·b + c in the unfused baseline. This holds on any machine, whichever versions it
//    has.
//  * Against the textbook recursion y_k ← a_k y_k + b_k ΔQ, J = s Σ y_k in long double, within the
//    rounding of the arithmetic: per step each z_k takes at most two roundings (a multiply and an
//    add), ΔQ one, and a_k, b_k carry one each from their own rounding: under 4 relative roundings of
//    2⁻⁵³ per step of |y_k|, which a stable recursion (0 < a_k < 1) does not amplify, so under
//    4n 2⁻⁵³ max_n |y_k| per term after n steps; the sum over the terms adds at most 2·terms + 2
//    more of Σ_k |y_k|. Bound: (4n + 2 terms + 2) 2⁻⁵³ s Σ_k max_n |y_k|.
TEST(Convolution, EveryVersionIsItsWrittenOutUpdateBitForBitAndTheRecursionToRounding) {
  const ExponentialSum set = *zielkeWeightingSet("kagawa");
  const int terms = static_cast<int>(set.weights.size());
  const double scale = 3.7;
  const int steps = 200;
  const InstructionSet sets[] = {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512};
  std::vector<int> pointCounts;
  for (int points = 1; points <= 40; ++points) pointCounts.push_back(points);
  pointCounts.push_back(762);
  double largestShareOfBound = 0.0;  // recorded: how far inside the bound the versions stay
  for (const double step : {1.6e-7, 1e-4}) {
    // The constructor's coefficients (exact_linear), in double and in long double.
    std::vector<double> decay(terms), gain(terms);
    std::vector<long double> exactDecay(terms), exactGain(terms);
    for (int k = 0; k < terms; ++k) {
      const double nDt = set.exponents[k] * step;
      decay[k] = std::exp(-nDt);
      gain[k] = set.weights[k] * (nDt > 1e-8 ? -std::expm1(-nDt) / nDt : 1.0 - 0.5 * nDt);
      const long double exactNDt = static_cast<long double>(set.exponents[k]) * step;
      exactDecay[k] = std::exp(-exactNDt);
      exactGain[k] = set.weights[k] * -std::expm1(-exactNDt) / exactNDt;
    }
    for (const int points : pointCounts) {
      SCOPED_TRACE("dtau " + std::to_string(step) + ", " + std::to_string(points) + " points");
      std::mt19937_64 random(points);
      std::uniform_real_distribution<double> flow(-1e-4, 1e-4);
      std::vector<std::vector<double>> levels(steps + 1, std::vector<double>(points));
      for (auto& level : levels) {
        for (double& q : level) q = flow(random);
      }
      // Written out: z_k ← a_k z_k + ΔQ, a multiply and an add, then S ← b_k z_k + S, [fused], one
      // point at a time.
      std::vector<double> writtenOut[2];
      for (const bool fused : {false, true}) {
        std::vector<double> z(static_cast<std::size_t>(terms) * points, 0.0), loss(points);
        auto multiplyAdd = [fused](double a, double b, double c) { return fused ? std::fma(a, b, c) : a * b + c; };
        for (int n = 1; n <= steps; ++n) {
          for (int j = 0; j < points; ++j) {
            const double change = levels[n][j] - levels[n - 1][j];
            double sum = 0.0;
            for (int k = 0; k < terms; ++k) {
              double& history = z[static_cast<std::size_t>(k) * points + j];
              history = decay[k] * history + change;  // never fused (friction/unsteady_friction.cpp)
              sum = multiplyAdd(gain[k], history, sum);
            }
            loss[j] = sum * scale;
          }
        }
        writtenOut[fused] = loss;
      }
      // The textbook recursion in long double.
      std::vector<long double> y(static_cast<std::size_t>(terms) * points, 0.0L), reference(points);
      std::vector<long double> largestTerm(terms, 0.0L);
      for (int n = 1; n <= steps; ++n) {
        for (int j = 0; j < points; ++j) {
          long double sum = 0.0L;
          for (int k = 0; k < terms; ++k) {
            long double& history = y[static_cast<std::size_t>(k) * points + j];
            history = exactDecay[k] * history +
                      exactGain[k] * (static_cast<long double>(levels[n][j]) - levels[n - 1][j]);
            sum += history;
            largestTerm[k] = std::max(largestTerm[k], std::abs(history));
          }
          reference[j] = scale * sum;
        }
      }
      long double magnitude = 0.0L;
      for (const long double term : largestTerm) magnitude += term;
      const double bound =
          static_cast<double>((4 * steps + 2 * terms + 2) * std::ldexp(1.0L, -53) * scale * magnitude);
      for (const InstructionSet version : sets) {
        if (!instructionSetAvailable(version)) continue;
        ConvolutionFriction friction(set, ConvolutionUpdate::exact_linear, step, points, scale, version);
        for (int n = 1; n <= steps; ++n) friction.update(levels[n].data(), levels[n - 1].data());
        const std::vector<double>& expected = writtenOut[fusesMultiplyAdds(version)];
        EXPECT_EQ(std::memcmp(friction.headLoss(), expected.data(), points * sizeof(double)), 0)
            << instructionSetName(version) << " against the update written out "
            << (fusesMultiplyAdds(version) ? "fused" : "unfused");
        double worst = 0.0;
        for (int j = 0; j < points; ++j) {
          worst = std::max(worst, static_cast<double>(std::abs(friction.headLoss()[j] - reference[j])));
        }
        EXPECT_LE(worst, bound) << instructionSetName(version);
        largestShareOfBound = std::max(largestShareOfBound, worst / bound);
      }
    }
  }
  RecordProperty("largest_error_over_bound", std::to_string(largestShareOfBound));
}

// The history's row stride: whole cache lines, an odd number of them, so that the rows of up to 64
// terms start at distinct offsets modulo 4 KB (no two rows 4K-alias), padding fewer than 16 doubles.
TEST(Convolution, HistoryRowsStartOnDistinctOffsetsModulo4KB) {
  EXPECT_EQ(convolutionRowStride(762), 776u);  // the rig: 96 lines would be even, 97
  EXPECT_EQ(convolutionRowStride(201), 216u);  // 26 lines → 27
  EXPECT_EQ(convolutionRowStride(1), 8u);
  for (std::size_t points = 1; points <= 3000; ++points) {
    const std::size_t stride = convolutionRowStride(points);
    ASSERT_GE(stride, points);
    ASSERT_LT(stride, points + 16);
    ASSERT_EQ(stride % 8, 0u) << points;
    std::vector<bool> taken(4096 / 64, false);
    for (std::size_t row = 0; row < 64; ++row) {
      const std::size_t line = (row * stride * sizeof(double)) % 4096 / 64;
      ASSERT_FALSE(taken[line]) << points << " points, row " << row;
      taken[line] = true;
    }
  }
}

}  // namespace
}  // namespace surge
