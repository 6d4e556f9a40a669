// A zero-filled array of doubles that starts on a 64-byte cache line. std::vector's storage is only
// 16-byte aligned, so a hot loop's 512-bit loads and stores at multiples of eight doubles from its start
// each straddle two cache lines; here they take one each (docs/performance.md §Kernels).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace surge {

inline constexpr std::size_t kCacheLineBytes = 64;
inline constexpr std::size_t kDoublesPerCacheLine = kCacheLineBytes / sizeof(double);

// `count` rounded up to whole cache lines of doubles: the stride that keeps every row of a
// [row][point] table on a line boundary.
constexpr std::size_t roundUpToCacheLines(std::size_t count) {
  return (count + kDoublesPerCacheLine - 1) / kDoublesPerCacheLine * kDoublesPerCacheLine;
}

class CacheAlignedArray {
 public:
  explicit CacheAlignedArray(std::size_t size) : size_(size) {
    const std::size_t bytes = roundUpToCacheLines(size == 0 ? 1 : size) * sizeof(double);
    values_.reset(static_cast<double*>(std::aligned_alloc(kCacheLineBytes, bytes)));
    if (!values_) throw std::bad_alloc();
    for (std::size_t i = 0; i < size; ++i) values_[i] = 0.0;
  }
  double* data() { return values_.get(); }
  const double* data() const { return values_.get(); }
  std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(double* values) const { std::free(values); }
  };
  std::unique_ptr<double[], Free> values_;
  std::size_t size_;
};

}  // namespace surge
