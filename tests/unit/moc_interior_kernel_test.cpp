// The MOC interior kernel's versions per instruction set against each other (bit for bit) and
// against the textbook quotient Q_P = (C_P − C_M)/(B_P + B_M) evaluated in long double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "segment/moc_interior_kernel.hpp"

namespace surge {
namespace {

struct KernelCase {
  std::vector<double> head, flow, loss, impedance, nextHead, nextFlow, highest, lowest;
};

// A pipe state with both flow directions, heads of either sign of slope and friction far from small
// (R|Q| up to 3B), so that every branch of the arithmetic is exercised.
KernelCase makeCase(int reaches, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  KernelCase c;
  for (int i = 0; i <= reaches; ++i) {
    c.head.push_back(50.0 + 20.0 * unit(random));
    c.flow.push_back(1e-4 * unit(random));
    c.loss.push_back(0.01 * unit(random));
    c.impedance.push_back(4e5 * (1.0 + unit(random)));
  }
  c.nextHead.assign(reaches + 1, -1.0);
  c.nextFlow.assign(reaches + 1, -1.0);
  c.highest.assign(reaches + 1, 55.0);
  c.lowest.assign(reaches + 1, 45.0);
  return c;
}

constexpr double kImpedance = 4.06e5, kQuadratic = 1.2e9, kLinear = 3e3;  // s/m², s/m⁵, s/m²

void run(MocInteriorKernel kernel, KernelCase& c, bool unsteady) {
  kernel(static_cast<int>(c.head.size()) - 1, kImpedance, kQuadratic, kLinear, c.head.data(), c.flow.data(),
         unsteady ? c.loss.data() : nullptr, c.impedance.data(), c.nextHead.data(), c.nextFlow.data(), c.highest.data(),
         c.lowest.data());
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

const MocSteadyFriction kFrictions[] = {MocSteadyFriction::none, MocSteadyFriction::frozen, MocSteadyFriction::perPoint};

TEST(MocInteriorKernel, EveryInstructionSetGivesTheBaselineBits) {
  int compared = 0;
  for (const InstructionSet set : {InstructionSet::avx2Fma, InstructionSet::avx512}) {
    if (!instructionSetAvailable(set)) continue;
    for (const MocSteadyFriction friction : kFrictions) {
      for (const bool unsteady : {false, true}) {
        for (const bool envelope : {false, true}) {
          // Short and long pipes, odd and even interiors, tails of every vector remainder.
          for (const int reaches : {1, 2, 3, 4, 5, 16, 17, 33, 760, 761}) {
            KernelCase expected = makeCase(reaches, 7u + static_cast<unsigned>(reaches));
            KernelCase actual = expected;
            run(mocInteriorKernel(friction, unsteady, envelope, InstructionSet::baseline), expected, unsteady);
            run(mocInteriorKernel(friction, unsteady, envelope, set), actual, unsteady);
            const std::string where = "set " + std::to_string(static_cast<int>(set)) + ", friction " +
                                      std::to_string(static_cast<int>(friction)) + ", unsteady " +
                                      std::to_string(unsteady) + ", envelope " + std::to_string(envelope) +
                                      ", reaches " + std::to_string(reaches);
            EXPECT_TRUE(sameBits(expected.nextHead, actual.nextHead)) << where;
            EXPECT_TRUE(sameBits(expected.nextFlow, actual.nextFlow)) << where;
            EXPECT_TRUE(sameBits(expected.highest, actual.highest)) << where;
            EXPECT_TRUE(sameBits(expected.lowest, actual.lowest)) << where;
            ++compared;
          }
        }
      }
    }
  }
  if (compared == 0) GTEST_SKIP() << "only the baseline version is available on this build or processor";
}

// The shared division (two points, one reciprocal) rounds four times where a division rounds once.
// The flow must still be the characteristic quotient to rounding: with ε = 2⁻⁵³, C_P and C_M carry an
// absolute error of a few ε(|C_P| + |C_M|), which the quotient scales by 1/D, and each of the ≤ 4
// roundings of the quotient adds ε|Q_P|. So |Q − Q_exact| ≤ k ε (|C_P| + |C_M|)/D + |Q_exact|), and
// the head C_P − B_P Q_P within k ε (|C_P| + B_P × that scale); k = 8 counts every rounding once.
TEST(MocInteriorKernel, FlowIsTheCharacteristicQuotientToRounding) {
  const double epsilon = std::ldexp(1.0, -53);
  for (const MocSteadyFriction friction : {MocSteadyFriction::frozen, MocSteadyFriction::perPoint}) {
    for (const int reaches : {2, 3, 760, 761}) {
      KernelCase c = makeCase(reaches, 11u);
      run(mocInteriorKernel(friction, true, true, widestInstructionSet()), c, true);
      double worstFlow = 0.0, worstHead = 0.0;  // in units of ε times the scale
      for (int i = 1; i < reaches; ++i) {
        using Long = long double;
        auto footImpedance = [&](int foot) {
          return friction == MocSteadyFriction::frozen
                     ? Long(kImpedance) + Long(kQuadratic) * std::abs(Long(c.flow[foot])) + Long(kLinear)
                     : Long(kImpedance) + Long(c.impedance[foot]);
        };
        const Long plus = Long(c.head[i - 1]) + Long(kImpedance) * c.flow[i - 1] - c.loss[i - 1];
        const Long minus = Long(c.head[i + 1]) - Long(kImpedance) * c.flow[i + 1] + c.loss[i + 1];
        const Long divisor = footImpedance(i - 1) + footImpedance(i + 1);
        const Long flow = (plus - minus) / divisor;
        const Long head = plus - footImpedance(i - 1) * flow;
        const Long flowScale = (std::abs(plus) + std::abs(minus)) / divisor + std::abs(flow);
        const Long headScale = std::abs(plus) + footImpedance(i - 1) * flowScale;
        worstFlow = std::max(worstFlow, double(std::abs(Long(c.nextFlow[i]) - flow) / (epsilon * flowScale)));
        worstHead = std::max(worstHead, double(std::abs(Long(c.nextHead[i]) - head) / (epsilon * headScale)));
      }
      EXPECT_LE(worstFlow, 8.0) << reaches;
      EXPECT_LE(worstHead, 8.0) << reaches;
    }
  }
}

}  // namespace
}  // namespace surge
