// The layout of a segment's arrays (util/staggered_arrays.hpp): the chosen element of each array on
// a cache line, no two arrays overlapping or starting within 512 bytes of each other modulo 4 KB,
// and zeros to start with, for lengths from one point to the 10 000-reach benchmark pipe.
#include <gtest/gtest.h>

#include <cstdint>

#include "util/staggered_arrays.hpp"

namespace surge {
namespace {

std::uintptr_t address(const double* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(StaggeredArrays, PutTheChosenElementOnALineAndKeepTheArraysApartModuloFourKilobytes) {
  for (const std::size_t length : {1u, 2u, 7u, 8u, 9u, 41u, 201u, 512u, 513u, 762u, 10001u}) {
    for (const int arrays : {1, 4, 5}) {
      for (const int onLine : {0, 1, 7}) {
        SCOPED_TRACE(std::to_string(length) + " doubles, " + std::to_string(arrays) + " arrays, element " +
                     std::to_string(onLine) + " on a line");
        StaggeredArrays layout(arrays, length);
        for (int k = 0; k < arrays; ++k) {
          const std::span<double> a = layout.array(k, onLine);
          ASSERT_EQ(a.size(), length);
          EXPECT_EQ(address(a.data() + onLine) % 64, 0u);
          for (const double value : a) ASSERT_EQ(value, 0.0);
          for (int j = 0; j < k; ++j) {
            const std::span<double> b = layout.array(j, onLine);
            EXPECT_GE(address(a.data()), address(b.data() + b.size())) << "arrays " << j << " and " << k << " overlap";
            const std::uintptr_t apart = (address(a.data()) - address(b.data())) % 4096;
            EXPECT_TRUE(apart >= 512 && apart <= 4096 - 512) << "arrays " << j << " and " << k << ": " << apart;
          }
          for (double& value : a) value = k + 1.0;  // writable to the end (ASan checks the bounds)
        }
      }
    }
  }
}

}  // namespace
}  // namespace surge
