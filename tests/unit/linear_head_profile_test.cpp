// The initial head along a pipe (segment/pipe_segment.hpp): linear between the end heads, with both
// ends exactly the nodes' heads, which the recorder relies on (it stores each pipe end's head series
// as its node's, recorder.hpp).
#include <gtest/gtest.h>

#include "segment/pipe_segment.hpp"

namespace surge {
namespace {

TEST(LinearHeadProfile, EndsAreTheEndHeadsExactly) {
  // Pairs where startHead + (endHead − startHead)·n/n is not endHead in double (found by search).
  struct Case {
    double start, end;
    int reaches;
  };
  for (const Case c : {Case{46.14, 10.7, 1}, Case{94.150426498046485, 14.885008014233344, 849},
                       Case{127.04624366274722, 17.890638728930906, 564}, Case{46.14, 46.0, 761}}) {
    const std::vector<double> heads = linearHeadProfile(c.start, c.end, c.reaches);
    ASSERT_EQ(heads.size(), static_cast<std::size_t>(c.reaches) + 1);
    EXPECT_EQ(heads.front(), c.start);
    EXPECT_EQ(heads.back(), c.end) << c.reaches << " reaches";
    // Interior: the linear formula as it was before the end was set exactly (the shipped networks'
    // results did not change).
    for (int i = 1; i < c.reaches; ++i) EXPECT_EQ(heads[i], c.start + (c.end - c.start) * i / c.reaches) << i;
  }
}

}  // namespace
}  // namespace surge
