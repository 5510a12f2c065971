// summary.json's breakdown pressure (fracsim::find_breakdown): the first peak of a wellbore
// pressure series that the pressure then falls from by at least 5%, not the series' largest
// value. Measured case it guards: the full-resolution 40 ft pair at ratio 0.9 broke down at
// 96.5 MPa (t = 2 s), and a pocket of crushed rock pumped up at t = 86 s reached 368 MPa,
// which the summary had called the breakdown.
#include <gtest/gtest.h>

#include <vector>

#include "fracsim/run.hpp"

namespace {

TEST(Breakdown, IsTheFirstPeakThePressureFallsFrom) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> p{57, 80, 96.5, 75, 60, 368, 60, 280};
  const fracsim::Breakdown b = fracsim::find_breakdown(t, p);
  EXPECT_TRUE(b.fell);
  EXPECT_EQ(b.index, 2u);
  EXPECT_DOUBLE_EQ(b.pressure, 96.5);
  EXPECT_DOUBLE_EQ(b.time, 2.0);
}

TEST(Breakdown, SmallWigglesBeforeThePeakAreNotTheBreakdown) {
  // A dip of 2% (below the 5% drop) on the way up is the noise of the coupled steps.
  const std::vector<double> t{0, 1, 2, 3, 4, 5};
  const std::vector<double> p{10, 20, 19.6, 30, 24, 25};
  const fracsim::Breakdown b = fracsim::find_breakdown(t, p);
  EXPECT_TRUE(b.fell);
  EXPECT_EQ(b.index, 3u);
  // With a 1% threshold the 2% dip counts.
  EXPECT_EQ(fracsim::find_breakdown(t, p, 0.01).index, 1u);
}

TEST(Breakdown, APressureThatNeverFallsGivesItsPeak) {
  const std::vector<double> t{0, 1, 2, 3};
  const std::vector<double> p{1, 2, 3, 2.9};  // a 3.3% fall: still building
  const fracsim::Breakdown b = fracsim::find_breakdown(t, p);
  EXPECT_FALSE(b.fell);
  EXPECT_EQ(b.index, 2u);
  EXPECT_DOUBLE_EQ(b.pressure, 3.0);
  const fracsim::Breakdown none = fracsim::find_breakdown({}, {});
  EXPECT_EQ(none.pressure, 0.0);
  EXPECT_FALSE(none.fell);
}

}  // namespace
