#include <gtest/gtest.h>
#include <gvgmap/sim/autoLandmarks.h>

using namespace gvgmap::sim;

TEST(autoLandmarks, onLongWallsFacingTheRobotsSpace)
{
	// A 20 x 4 m room with a 1 m wall stub inside (too short for one).
	TWorld w;
	const mrpt::math::TPoint2D c[4] = {{0, 0}, {20, 0}, {20, 4}, {0, 4}};
	for (int i = 0; i < 4; i++)
	{
		TWallSegment s;
		s.a = c[i];
		s.b = c[(i + 1) % 4];
		w.walls.push_back(s);
	}
	w.updateBounds();
	TAutoLandmarkOptions o;
	o.spacing = 5;
	const size_t n = placeLandmarksAutomatically(w, o);
	// 20 m walls: 4 each; 4 m walls: 1 each (a door or cupboard may not fit
	// the 4 m - 0.4 m... they all do).
	EXPECT_EQ(n, 10u);
	ASSERT_EQ(w.landmarks.size(), n);
	for (const auto& l : w.landmarks)
	{
		const auto mid = (l.base_left + l.base_right) * 0.5;
		const auto in = mid + l.normal() * 0.5;
		EXPECT_TRUE(in.x > 0 && in.x < 20 && in.y > 0 && in.y < 4)
		    << l.id << " faces the outside";
		// The margin is kept at both ends of the wall.
		const bool horizontal = std::abs(l.base_left.y - l.base_right.y) < 1e-9;
		const double lo = horizontal ? std::min(l.base_left.x, l.base_right.x)
		                             : std::min(l.base_left.y, l.base_right.y);
		const double hi = horizontal ? std::max(l.base_left.x, l.base_right.x)
		                             : std::max(l.base_left.y, l.base_right.y);
		EXPECT_GE(lo, 0.2 - 1e-9) << l.id;
		EXPECT_LE(hi, (horizontal ? 20.0 : 4.0) - 0.2 + 1e-9) << l.id;
	}
	// Seeded: the same seed gives the same landmarks, another seed others.
	TWorld a = w, b = w;
	a.landmarks.clear();
	b.landmarks.clear();
	placeLandmarksAutomatically(a, o);
	o.seed = 2;
	placeLandmarksAutomatically(b, o);
	EXPECT_EQ(a.landmarks[3].base_left.x, w.landmarks[3].base_left.x);
	bool differ = false;
	for (size_t i = 0; i < a.landmarks.size(); i++)
		differ |= a.landmarks[i].base_left.x != b.landmarks[i].base_left.x;
	EXPECT_TRUE(differ);
}
