#include <gtest/gtest.h>
#include <gvgmap/gvg/junctionMatching.h>

using gvgmap::gvg::matchPoints;
using gvgmap::gvg::TMatchStats;
using mrpt::math::TPoint2D;

TEST(junctionMatching, bothEmpty)
{
	const TMatchStats s = matchPoints({}, {}, 1.0);
	EXPECT_EQ(s.true_positives, 0u);
	EXPECT_EQ(s.false_positives, 0u);
	EXPECT_EQ(s.false_negatives, 0u);
	EXPECT_DOUBLE_EQ(s.precision, 1.0);
	EXPECT_DOUBLE_EQ(s.recall, 1.0);
	EXPECT_DOUBLE_EQ(s.f1, 1.0);
	EXPECT_DOUBLE_EQ(s.median_error, 0.0);
	EXPECT_TRUE(s.matches.empty());
}

TEST(junctionMatching, nothingDetected)
{
	const TMatchStats s = matchPoints({}, {{0, 0}, {5, 5}}, 1.0);
	EXPECT_EQ(s.false_negatives, 2u);
	EXPECT_DOUBLE_EQ(s.precision, 1.0);
	EXPECT_DOUBLE_EQ(s.recall, 0.0);
	EXPECT_DOUBLE_EQ(s.f1, 0.0);
}

TEST(junctionMatching, emptyReference)
{
	const TMatchStats s = matchPoints({{1, 1}}, {}, 1.0);
	EXPECT_EQ(s.false_positives, 1u);
	EXPECT_DOUBLE_EQ(s.precision, 0.0);
	EXPECT_DOUBLE_EQ(s.recall, 1.0);
}

TEST(junctionMatching, exactAndOutsideRadius)
{
	// d0 matches r0 at 0.3, d1 is 1.5 m from r1 (outside 1 m), d2 is exact.
	const std::vector<TPoint2D> det = {{0.3, 0}, {10, 1.5}, {20, 20}};
	const std::vector<TPoint2D> ref = {{0, 0}, {10, 0}, {20, 20}};
	const TMatchStats s = matchPoints(det, ref, 1.0);
	EXPECT_EQ(s.true_positives, 2u);
	EXPECT_EQ(s.false_positives, 1u);
	EXPECT_EQ(s.false_negatives, 1u);
	EXPECT_DOUBLE_EQ(s.precision, 2.0 / 3.0);
	EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
	ASSERT_EQ(s.matches.size(), 2u);
	EXPECT_EQ(s.matches[0], std::make_pair(2, 2));
	EXPECT_EQ(s.matches[1], std::make_pair(0, 0));
	EXPECT_NEAR(s.median_error, 0.15, 1e-12);
	EXPECT_NEAR(s.max_error, 0.3, 1e-12);
	EXPECT_NEAR(s.mean_error, 0.15, 1e-12);
	// The radius is inclusive.
	EXPECT_EQ(matchPoints(det, ref, 1.5).true_positives, 3u);
}

TEST(junctionMatching, duplicatesMatchOnce)
{
	// Two detections of the same reference junction: one is a false
	// positive; the nearer one wins.
	const std::vector<TPoint2D> det = {{0.4, 0}, {0.1, 0}, {0.1, 0}};
	const std::vector<TPoint2D> ref = {{0, 0}};
	const TMatchStats s = matchPoints(det, ref, 1.0);
	EXPECT_EQ(s.true_positives, 1u);
	EXPECT_EQ(s.false_positives, 2u);
	EXPECT_EQ(s.false_negatives, 0u);
	ASSERT_EQ(s.matches.size(), 1u);
	EXPECT_EQ(s.matches[0], std::make_pair(1, 0));  // ties: lower index
	EXPECT_DOUBLE_EQ(s.precision, 1.0 / 3.0);
	EXPECT_DOUBLE_EQ(s.recall, 1.0);
	EXPECT_DOUBLE_EQ(s.f1, 0.5);
}

TEST(junctionMatching, greedyTakesTheNearestPairFirst)
{
	// d0 is 0.5 from r0 and 0.2 from r1; d1 is 0.3 from r1, 2.0 from r0.
	// Greedy: (d0, r1) at 0.2 first; d1 cannot take r1 any more, and the
	// only detection within 0.6 m of r0 is d0, already used.
	const std::vector<TPoint2D> det = {{0.5, 0}, {1.0, 0}};
	const std::vector<TPoint2D> ref = {{0, 0}, {0.7, 0}};
	const TMatchStats s = matchPoints(det, ref, 0.6);
	ASSERT_EQ(s.matches.size(), 1u);
	EXPECT_EQ(s.matches[0], std::make_pair(0, 1));
	EXPECT_EQ(s.false_positives, 1u);
	EXPECT_EQ(s.false_negatives, 1u);
	EXPECT_NEAR(s.max_error, 0.2, 1e-12);
	// With a 1 m radius d1 reaches r0 (exactly 1.0 m): two matches.
	const TMatchStats t = matchPoints(det, ref, 1.0);
	EXPECT_EQ(t.true_positives, 2u);
	EXPECT_NEAR(t.max_error, 1.0, 1e-12);
	EXPECT_NEAR(t.median_error, 0.6, 1e-12);
}
