// The SPH momentum interior loop's two versions (segment/sph_momentum_interior.hpp): the explicit
// AVX-512 one must write the portable loop's bits, for every variant and every length (each
// remainder of its eight-particle blocks), and nothing outside the particles it is given.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "segment/sph_momentum_interior.hpp"

namespace surge {
namespace {

struct StageCase {
  std::vector<double> head, flow, loss, impedance, base, out;
};

// A stage's level with flows of both signs, so that about half the pairs approach. Every fifth flow
// repeats its left neighbour and every seventh is −0, so that some approach speeds are exactly
// zero, of either sign.
StageCase makeCase(int reaches, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  StageCase c;
  for (int i = 0; i <= reaches; ++i) {
    c.head.push_back(50.0 + 20.0 * unit(random));
    double q = 1e-4 * unit(random);
    if (i > 0 && i % 5 == 0) q = c.flow.back();
    if (i % 7 == 3) q = -0.0;
    c.flow.push_back(q);
    c.loss.push_back(0.01 * unit(random));
    c.impedance.push_back(4e5 * (1.0 + unit(random)));
    c.base.push_back(1e-4 * unit(random));
  }
  c.out.assign(reaches + 1, -1.0);  // sentinels outside first..last
  return c;
}

// Coefficients of the seed's pipe at Δx = 0.02 m and Cr ≈ 1 (orders of magnitude only: the test is
// of the arithmetic, which must match for any values).
SphMomentumCoefficients coefficients(bool plain) {
  SphMomentumCoefficients c;
  c.w1 = 27.3;
  c.w2 = 1.9;
  c.linear1 = 0.21;
  c.linear2 = 0.013;
  c.quadratic1 = 310.0;
  c.quadratic2 = 17.0;
  c.momentumRate = 2.9e-7;
  c.unsteadyRate = 1.4e-5;
  c.frictionFactor = 1.4e-5;
  c.frictionQuadratic = 1.2e9;
  c.frictionLinear = 3e3;
  c.a = plain ? 0.0 : 0.75;
  c.b = plain ? 1.0 : 0.25;
  return c;
}

void run(SphMomentumInterior interior, const SphMomentumCoefficients& c, StageCase& s) {
  const int n = static_cast<int>(s.head.size()) - 1;
  interior(c, 2, n - 2, s.loss.data(), s.impedance.data(), s.head.data(), s.flow.data(), s.base.data(), s.out.data());
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

const SteadyFrictionKind kFrictions[] = {SteadyFrictionKind::none, SteadyFrictionKind::frozen, SteadyFrictionKind::quasi};

// `count` doubles placed against an inaccessible page, right after the last one (`atEnd`) or right
// before the first: a read outside them faults.
class GuardedArray {
 public:
  GuardedArray(const std::vector<double>& values, bool atEnd) : count_(values.size()) {
    const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    const std::size_t bytes = count_ * sizeof(double), dataPages = (bytes + page - 1) / page + 1;
    size_ = (dataPages + 1) * page;
    char* base = static_cast<char*>(mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    if (base == MAP_FAILED) throw std::runtime_error("mmap failed");
    base_ = base;
    char* guard = atEnd ? base + dataPages * page : base;
    if (mprotect(guard, page, PROT_NONE) != 0) throw std::runtime_error("mprotect failed");
    data_ = reinterpret_cast<double*>(atEnd ? guard - bytes : guard + page);
    std::memcpy(data_, values.data(), bytes);
  }
  ~GuardedArray() { munmap(base_, size_); }
  GuardedArray(const GuardedArray&) = delete;
  GuardedArray& operator=(const GuardedArray&) = delete;
  double* data() { return data_; }
  std::vector<double> values() const { return {data_, data_ + count_}; }

 private:
  std::size_t count_, size_ = 0;
  void* base_ = nullptr;
  double* data_ = nullptr;
};

// Each explicit version (AVX-512, AVX2) against the portable loop.
void expectPortableBits(InstructionSet version) {
  int variants = 0;
  for (SteadyFrictionKind friction : kFrictions) {
    for (bool unsteady : {false, true}) {
      for (bool plain : {false, true}) {
        for (bool quadratic : {false, true}) {
          ++variants;
          const SphMomentumCoefficients c = coefficients(plain);
          const SphMomentumInterior portable = sphMomentumInterior(friction, unsteady, plain, quadratic, InstructionSet::baseline);
          const SphMomentumInterior explicitVersion = sphMomentumInterior(friction, unsteady, plain, quadratic, version);
          ASSERT_NE(portable, explicitVersion);
          // Interiors of 1 to 37 particles (reaches 4…40): every remainder of the blocks, with 0 to 4 blocks.
          for (int reaches = 4; reaches <= 40; ++reaches) {
            StageCase expected = makeCase(reaches, 17u * reaches + static_cast<unsigned>(variants));
            StageCase actual = expected;
            run(portable, c, expected);
            run(explicitVersion, c, actual);
            const std::string where = "variant " + std::to_string(variants) + ", " + std::to_string(reaches) + " reaches";
            ASSERT_TRUE(sameBits(expected.out, actual.out)) << where;
            // Only particles 2..n−2 are written.
            for (int i : {0, 1, reaches - 1, reaches}) ASSERT_EQ(actual.out[i], -1.0) << where << ", particle " << i;
            for (int i = 2; i <= reaches - 2; ++i) ASSERT_NE(actual.out[i], -1.0) << where << ", particle " << i;
            // Nothing outside particles 0..n is read or written: each array against an
            // inaccessible page after its last element, then before its first (a read past one faults).
            for (bool atEnd : {true, false}) {
              const StageCase source = makeCase(reaches, 17u * reaches + static_cast<unsigned>(variants));
              GuardedArray head(source.head, atEnd), flow(source.flow, atEnd), loss(source.loss, atEnd);
              GuardedArray impedance(source.impedance, atEnd), base(source.base, atEnd), out(source.out, atEnd);
              explicitVersion(c, 2, reaches - 2, loss.data(), impedance.data(), head.data(), flow.data(), base.data(),
                             out.data());
              ASSERT_TRUE(sameBits(expected.out, out.values())) << where << (atEnd ? ", guarded after" : ", guarded before");
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(variants, 24);
}

TEST(SphMomentumInterior, ExplicitAvx512WritesThePortableLoopsBitsForEveryVariantAndLength) {
  if (!instructionSetAvailable(InstructionSet::avx512)) GTEST_SKIP() << "this processor has no AVX-512F";
  expectPortableBits(InstructionSet::avx512);
}

TEST(SphMomentumInterior, ExplicitAvx2WritesThePortableLoopsBitsForEveryVariantAndLength) {
  if (!instructionSetAvailable(InstructionSet::avx2Fma)) GTEST_SKIP() << "this processor has no AVX2";
  expectPortableBits(InstructionSet::avx2Fma);
}

// The variants differ where they should: each term (unsteady loss, friction, blend, quadratic
// viscosity) changes the result, so a version that ignored one could not pass the test above.
TEST(SphMomentumInterior, EachVariantsTermChangesTheResult) {
  auto result = [](SteadyFrictionKind friction, bool unsteady, bool plain, bool quadratic) {
    StageCase s = makeCase(30, 5u);
    run(sphMomentumInterior(friction, unsteady, plain, quadratic, InstructionSet::baseline), coefficients(plain), s);
    return s.out;
  };
  const std::vector<double> none = result(SteadyFrictionKind::none, false, true, false);
  EXPECT_FALSE(sameBits(none, result(SteadyFrictionKind::frozen, false, true, false)));
  EXPECT_FALSE(sameBits(none, result(SteadyFrictionKind::quasi, false, true, false)));
  EXPECT_FALSE(sameBits(none, result(SteadyFrictionKind::none, true, true, false)));
  EXPECT_FALSE(sameBits(none, result(SteadyFrictionKind::none, false, false, false)));
  EXPECT_FALSE(sameBits(none, result(SteadyFrictionKind::none, false, true, true)));
}

// The positive part is the select form: +0 for −0 and for NaN, as vmaxpd(x, 0) gives.
TEST(SphMomentumInterior, PositivePartIsPlusZeroForMinusZeroAndNaN) {
  EXPECT_EQ(sphPositivePart(2.5), 2.5);
  EXPECT_FALSE(std::signbit(sphPositivePart(-0.0)));
  EXPECT_FALSE(std::signbit(sphPositivePart(-3.0)));
  EXPECT_EQ(sphPositivePart(std::nan("")), 0.0);
  EXPECT_EQ(sphPairViscousFlux(3.0, 1.0, 0.5, 0.25), 2.0 * (0.5 + 0.25 * 2.0));
  EXPECT_EQ(sphPairViscousFlux(1.0, 3.0, 0.5, 0.25), 0.0);
}

}  // namespace
}  // namespace surge
