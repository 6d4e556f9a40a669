// The MOC interior kernel's versions per instruction set: the fused ones against each other (bit for
// bit), every one against the textbook quotient Q_P = (C_P − C_M)/(B_P + B_M) evaluated in long
// double, and what each writes (points 1…n−1 only, the envelope as the running extremes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "segment/moc_interior_kernel.hpp"
#include "stretch_comparison.hpp"

namespace surge {
namespace {

struct KernelCase {
  std::vector<double> head, flow, loss, impedance, nextHead, nextFlow, highest, lowest;
};

// A pipe state with both flow directions and heads sloping either way; the friction impedance is up to
// 0.3 B for the frozen law (R|Q| with R = 1.2e9 s²/m⁵, |Q| ≤ 1e-4 m³/s) and up to 2 B per point, so
// that friction is far from negligible in the quotient.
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
  // Sentinels: the kernel must leave points 0 and n of the new level alone.
  c.nextHead.assign(reaches + 1, -1.0);
  c.nextFlow.assign(reaches + 1, -1.0);
  for (int i = 0; i <= reaches; ++i) {
    c.highest.push_back(50.0 + 5.0 * unit(random));
    c.lowest.push_back(50.0 - 5.0 * unit(random));
  }
  return c;
}

constexpr double kImpedance = 4.06e5, kQuadratic = 1.2e9, kLinear = 3e3;  // B (s/m²), R (s²/m⁵), R_lin (s/m²)

void run(MocInteriorKernel kernel, KernelCase& c, bool unsteady) {
  kernel(static_cast<int>(c.head.size()) - 1, kImpedance, kQuadratic, kLinear, c.head.data(), c.flow.data(),
         unsteady ? c.loss.data() : nullptr, c.impedance.data(), c.nextHead.data(), c.nextFlow.data(), c.highest.data(),
         c.lowest.data());
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

const SteadyFrictionKind kFrictions[] = {SteadyFrictionKind::none, SteadyFrictionKind::frozen, SteadyFrictionKind::quasi};
const InstructionSet kSets[] = {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512};

// Interiors of 0 to 39 points (every remainder of the 16-point blocks, with 0, 1 and 2 blocks), and
// 759 and 760 (the rig's 761 reaches).
std::vector<int> reachCounts() {
  std::vector<int> counts;
  for (int reaches = 1; reaches <= 40; ++reaches) counts.push_back(reaches);
  counts.push_back(760);
  counts.push_back(761);
  return counts;
}

std::string describe(InstructionSet set, SteadyFrictionKind friction, bool unsteady, bool envelope, int reaches) {
  return std::string(instructionSetName(set)) + ", friction " + std::to_string(static_cast<int>(friction)) +
         ", unsteady " + std::to_string(unsteady) + ", envelope " + std::to_string(envelope) + ", reaches " +
         std::to_string(reaches);
}

TEST(MocInteriorKernel, EveryFusedVersionGivesTheSameBits) {
  std::vector<InstructionSet> fused;
  for (const InstructionSet set : kSets) {
    if (instructionSetAvailable(set) && fusesMultiplyAdds(set)) fused.push_back(set);
  }
  if (fused.size() < 2) GTEST_SKIP() << "fewer than two fused versions on this build or processor";
  for (std::size_t v = 1; v < fused.size(); ++v) {
    for (const SteadyFrictionKind friction : kFrictions) {
      for (const bool unsteady : {false, true}) {
        for (const bool envelope : {false, true}) {
          for (const int reaches : reachCounts()) {
            KernelCase expected = makeCase(reaches, 7u + static_cast<unsigned>(reaches));
            KernelCase actual = expected;
            run(mocInteriorKernel(friction, unsteady, envelope, fused[0]), expected, unsteady);
            run(mocInteriorKernel(friction, unsteady, envelope, fused[v]), actual, unsteady);
            const std::string where = describe(fused[v], friction, unsteady, envelope, reaches);
            EXPECT_TRUE(sameBits(expected.nextHead, actual.nextHead)) << where;
            EXPECT_TRUE(sameBits(expected.nextFlow, actual.nextFlow)) << where;
            EXPECT_TRUE(sameBits(expected.highest, actual.highest)) << where;
            EXPECT_TRUE(sameBits(expected.lowest, actual.lowest)) << where;
          }
        }
      }
    }
  }
}

// Every available version against the quotient in long double. With ε = 2⁻⁵³, first-order error
// counts (unfused, the larger): C_P and C_M carry up to 3 roundings each, so N = C_P − C_M is off by
// ≤ 4ε(|C_P| + |C_M|); D = B_P + B_M by ≤ 4ε relative; the shared division rounds 4 times (D_k cancels
// to first order). So |Q − Q_exact| ≤ ε (4 (|C_P| + |C_M|)/D + 8 |Q|) ≤ 8 ε·scale with
// scale = (|C_P| + |C_M|)/D + |Q|; the head C_P − B_P Q adds C_P's 3ε|C_P|, B_P times the flow error,
// B_P's own 3ε and two roundings: ≤ 13 ε (|C_P| + B_P·scale). The bounds are those counts plus one
// unit for second-order terms; a fused version's counts are lower (7 and 10). The test also checks
// what the kernel writes: points 0 and n never, the envelope as the extremes of the old envelope,
// the old level's heads and the new ones.
TEST(MocInteriorKernel, EveryVersionIsTheCharacteristicQuotientToRounding) {
  const double epsilon = std::ldexp(1.0, -53);
  for (const InstructionSet set : kSets) {
    if (!instructionSetAvailable(set)) continue;
    for (const SteadyFrictionKind friction : kFrictions) {
      for (const bool unsteady : {false, true}) {
        for (const int reaches : reachCounts()) {
          const KernelCase before = makeCase(reaches, 11u + static_cast<unsigned>(reaches));
          KernelCase c = before;
          run(mocInteriorKernel(friction, unsteady, true, set), c, unsteady);
          const std::string where = describe(set, friction, unsteady, true, reaches);
          for (const int end : {0, reaches}) {
            EXPECT_EQ(c.nextHead[end], -1.0) << where;
            EXPECT_EQ(c.nextFlow[end], -1.0) << where;
            EXPECT_EQ(c.highest[end], before.highest[end]) << where;
            EXPECT_EQ(c.lowest[end], before.lowest[end]) << where;
          }
          double worstFlow = 0.0, worstHead = 0.0;  // in units of ε times the scale
          for (int i = 1; i < reaches; ++i) {
            using Long = long double;
            auto footImpedance = [&](int foot) {
              if (friction == SteadyFrictionKind::none) return Long(kImpedance);
              return friction == SteadyFrictionKind::frozen
                         ? Long(kImpedance) + Long(kQuadratic) * std::abs(Long(c.flow[foot])) + Long(kLinear)
                         : Long(kImpedance) + Long(c.impedance[foot]);
            };
            const Long loss = unsteady ? Long(1) : Long(0);
            const Long plus = Long(c.head[i - 1]) + Long(kImpedance) * c.flow[i - 1] - loss * c.loss[i - 1];
            const Long minus = Long(c.head[i + 1]) - Long(kImpedance) * c.flow[i + 1] + loss * c.loss[i + 1];
            const Long divisor = footImpedance(i - 1) + footImpedance(i + 1);
            const Long flow = (plus - minus) / divisor;
            const Long head = plus - footImpedance(i - 1) * flow;
            const Long flowScale = (std::abs(plus) + std::abs(minus)) / divisor + std::abs(flow);
            const Long headScale = std::abs(plus) + footImpedance(i - 1) * flowScale;
            worstFlow = std::max(worstFlow, double(std::abs(Long(c.nextFlow[i]) - flow) / (epsilon * flowScale)));
            worstHead = std::max(worstHead, double(std::abs(Long(c.nextHead[i]) - head) / (epsilon * headScale)));
            // The old level's head, then the new one (two steps' extremes in one pass).
            EXPECT_EQ(c.highest[i], std::max({before.highest[i], c.head[i], c.nextHead[i]})) << where << ", point " << i;
            EXPECT_EQ(c.lowest[i], std::min({before.lowest[i], c.head[i], c.nextHead[i]})) << where << ", point " << i;
          }
          EXPECT_LE(worstFlow, 9.0) << where;
          EXPECT_LE(worstHead, 14.0) << where;
        }
      }
    }
  }
}

// The in-place versions (a segment that keeps one level): the new level 24 points below the old one
// on a sweep up, above it on a sweep down, in one array that holds both. Each must give the bits of
// the two-level kernel of its instruction set, envelope included, and write nothing of that array
// but the new level's points 1 … n − 1.
TEST(MocInteriorKernel, InPlaceVersionsGiveTheBitsOfTheTwoLevelKernel) {
  // Without friction there is none: such a pipe keeps two levels.
  EXPECT_EQ(mocInteriorKernelInPlace(SteadyFrictionKind::none, false, MocSweep::ascending, InstructionSet::baseline),
            nullptr);
  for (const InstructionSet set : kSets) {
    if (!instructionSetAvailable(set)) continue;
    for (const SteadyFrictionKind friction : {SteadyFrictionKind::frozen, SteadyFrictionKind::quasi}) {
      for (const bool envelope : {false, true}) {
        for (const MocSweep sweep : {MocSweep::ascending, MocSweep::descending}) {
          for (const int reaches : reachCounts()) {
            KernelCase expected = makeCase(reaches, 13u + static_cast<unsigned>(reaches));
            const std::size_t points = static_cast<std::size_t>(reaches) + 1, shift = kMocInPlaceShift;
            // The old level in the middle of each array, room for the new one on either side.
            std::vector<double> heads(points + 2 * shift, -2.0), flows(points + 2 * shift, -2.0);
            std::copy(expected.head.begin(), expected.head.end(), heads.begin() + shift);
            std::copy(expected.flow.begin(), expected.flow.end(), flows.begin() + shift);
            const std::vector<double> headsBefore = heads, flowsBefore = flows;
            KernelCase actual = expected;
            run(mocInteriorKernel(friction, false, envelope, set), expected, false);
            const std::ptrdiff_t to = sweep == MocSweep::ascending ? 0 : 2 * kMocInPlaceShift;
            mocInteriorKernelInPlace(friction, envelope, sweep, set)(
                reaches, kImpedance, kQuadratic, kLinear, heads.data() + shift, flows.data() + shift, nullptr,
                actual.impedance.data(), heads.data() + to, flows.data() + to, actual.highest.data(),
                actual.lowest.data());
            const std::string where = describe(set, friction, false, envelope, reaches) +
                                      (sweep == MocSweep::ascending ? ", up" : ", down");
            for (std::size_t slot = 0; slot < heads.size(); ++slot) {
              const bool written = slot > static_cast<std::size_t>(to) && slot < static_cast<std::size_t>(to) + points - 1;
              const std::size_t point = slot - static_cast<std::size_t>(to);
              if (written) {
                ASSERT_TRUE(testing::sameBits(&heads[slot], &expected.nextHead[point], 1)) << where << ", point " << point;
                ASSERT_TRUE(testing::sameBits(&flows[slot], &expected.nextFlow[point], 1)) << where << ", point " << point;
              } else {
                ASSERT_TRUE(testing::sameBits(&heads[slot], &headsBefore[slot], 1)) << where << ", slot " << slot;
                ASSERT_TRUE(testing::sameBits(&flows[slot], &flowsBefore[slot], 1)) << where << ", slot " << slot;
              }
            }
            EXPECT_TRUE(sameBits(expected.highest, actual.highest)) << where;
            EXPECT_TRUE(sameBits(expected.lowest, actual.lowest)) << where;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace surge
