// SPDX-License-Identifier: MIT
#include "motif/eval/scoring.h"

#include <gtest/gtest.h>

namespace motif::eval {
namespace {

TEST(OneToOne, DuplicatesAndSpanningOccurrencesScoreOnce) {
  const Interval truth[] = {{0, 100}, {100, 200}, {200, 300}};
  // A duplicate of the first, one spanning the second and third, and a miss.
  const Interval reported[] = {{5, 95}, {0, 100}, {100, 300}, {500, 600}};
  const OneToOneScore s = ScoreOneToOne(truth, reported);
  EXPECT_EQ(s.matched, 2);  // the exact first, and the long one with one of the two it spans
  EXPECT_EQ(s.reported, 4);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.median_start_error, 0.0);
  EXPECT_DOUBLE_EQ(s.median_end_error, 50.0);  // 0 and 100
}

TEST(OneToOne, HalfOfTheShorterIsTheThresholdAndNeutralMissesDoNotCount) {
  const Interval truth[] = {{0, 100}};
  EXPECT_EQ(ScoreOneToOne(truth, std::vector<Interval>{{50, 150}}).matched, 1);
  EXPECT_EQ(ScoreOneToOne(truth, std::vector<Interval>{{51, 151}}).matched, 0);
  const OneToOneScore s = ScoreOneToOne(truth, std::vector<Interval>{{0, 100}, {300, 400, -1, true}});
  EXPECT_EQ(s.reported, 1);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
}

TEST(OneToOne, BestOfTopGroups) {
  const Interval truth[] = {{0, 100}, {200, 300}};
  const std::vector<std::vector<Interval>> groups = {{{0, 100}}, {{0, 100}, {200, 300}}, {{0, 100}, {200, 300}, {400, 500}}};
  EXPECT_DOUBLE_EQ(BestGroupScore(truth, groups, 1).recall, 0.5);
  const OneToOneScore s = BestGroupScore(truth, groups, 3);
  EXPECT_DOUBLE_EQ(s.f1, 1.0);
}

}  // namespace
}  // namespace motif::eval
