// Arrays of doubles of one length in one allocation, for a segment's state at its grid points: each
// array's chosen element starts a 64-byte cache line, and no two arrays start within 512 bytes of
// each other modulo 4 KB. std::vector's storage is only 16-byte aligned and lands anywhere modulo
// 4 KB: on the Intel machine a kernel's vector stores then straddle cache lines, and where a load
// stream sits just past a store stream modulo 4 KB the loads wait on the stores (4K aliasing). The
// MOC segment puts point 1 of its heads and flows on a line (its interior kernel stores from point 1
// on): frictionless at 10 000 reaches 0.41 against 0.72–0.75 ns a node-step, steady 0.50 against
// 0.54–0.56 (docs/performance.md §Kernels).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <span>

namespace surge {

class StaggeredArrays {
 public:
  // `arrays` arrays of `length` doubles, zero-filled.
  StaggeredArrays(int arrays, std::size_t length) : length_(length) {
    // A slot: the length rounded up to whole cache lines plus one line (for the element put on a
    // line), then lines added until every pair of slots k apart (0 < k < arrays) starts at least
    // kApart bytes from a multiple of 4 KB apart.
    std::size_t bytes = ((length * sizeof(double) + kLine - 1) / kLine + 1) * kLine;
    auto staggered = [&](std::size_t stride) {
      for (int k = 1; k < arrays; ++k) {
        const std::size_t offset = (static_cast<std::size_t>(k) * stride) % kPage;
        if (offset < kApart || offset > kPage - kApart) return false;
      }
      return true;
    };
    for (std::size_t added = 0; added < kPage / kLine && !staggered(bytes); ++added) bytes += kLine;
    slotDoubles_ = bytes / sizeof(double);
    const std::size_t total = (bytes * static_cast<std::size_t>(arrays) + kPage - 1) / kPage * kPage;
    values_.reset(static_cast<double*>(std::aligned_alloc(kPage, total)));
    if (!values_) throw std::bad_alloc();
    for (std::size_t i = 0; i < total / sizeof(double); ++i) values_[i] = 0.0;
  }
  // Array k, with its element `onLine` (0 … 7) at the start of a cache line.
  std::span<double> array(int k, int onLine) const {
    const std::size_t shift = (kDoublesPerLine - static_cast<std::size_t>(onLine)) % kDoublesPerLine;
    return {values_.get() + static_cast<std::size_t>(k) * slotDoubles_ + shift, length_};
  }

 private:
  static constexpr std::size_t kLine = 64, kPage = 4096, kApart = 512, kDoublesPerLine = kLine / sizeof(double);
  struct Free {
    void operator()(double* values) const { std::free(values); }
  };
  std::unique_ptr<double[], Free> values_;
  std::size_t length_, slotDoubles_ = 0;
};

}  // namespace surge
