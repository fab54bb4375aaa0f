#include <gtest/gtest.h>
#include <gvgmap/sim/CLaserSimulator.h>

#include <cmath>

using namespace gvgmap::sim;

namespace
{
TWorld room(double w, double h)
{
	TWorld world;
	const mrpt::math::TPoint2D p[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
	for (int i = 0; i < 4; i++)
	{
		TWallSegment s;
		s.a = p[i];
		s.b = p[(i + 1) % 4];
		world.walls.push_back(s);
	}
	world.updateBounds();
	return world;
}

/** Analytic range from (x, y) in direction a inside the [0,w]x[0,h] box. */
double boxRange(double x, double y, double a, double w, double h)
{
	const double c = std::cos(a), s = std::sin(a);
	double r = 1e9;
	if (c > 1e-12)
		r = std::min(r, (w - x) / c);
	if (c < -1e-12)
		r = std::min(r, -x / c);
	if (s > 1e-12)
		r = std::min(r, (h - y) / s);
	if (s < -1e-12)
		r = std::min(r, -y / s);
	return r;
}
}  // namespace

TEST(CLaserSimulator, rangesMatchAnalyticDistancesInABox)
{
	const TWorld w = room(10, 6);
	TLaserSimOptions o;
	const CLaserSimulator sim(w, o);
	std::vector<double> r;
	for (const double yaw : {0.0, 0.7, -2.0, 3.1})
	{
		sim.castRanges({2.0, 3.5, yaw}, r);
		ASSERT_EQ(r.size(), 361u);
		for (int k = 0; k < 361; k++)
		{
			const double a = yaw - M_PI / 2 + k * M_PI / 360;
			EXPECT_NEAR(r[k], boxRange(2.0, 3.5, a, 10, 6), 1e-9)
			    << "yaw " << yaw << " beam " << k;
		}
	}
	// Straight ahead, left, right.
	sim.castRanges({2.0, 3.5, 0}, r);
	EXPECT_NEAR(r[180], 8.0, 1e-9);
	EXPECT_NEAR(r[360], 2.5, 1e-9);
	EXPECT_NEAR(r[0], 3.5, 1e-9);
}

TEST(CLaserSimulator, fullTurnHokuyoAndNearerWallHides)
{
	TWorld w = room(10, 6);
	TWallSegment pillar;  // a wall piece 1 m ahead, 0.4 m wide
	pillar.a = {3.0, 3.3};
	pillar.b = {3.0, 3.7};
	w.walls.push_back(pillar);
	TLaserSimOptions o;
	o.aperture_deg = 360;
	o.beams = 1081;  // wraps: last beam == first direction + 360 deg
	const CLaserSimulator sim(w, o);
	std::vector<double> r;
	sim.castRanges({2.0, 3.5, M_PI}, r);
	// Beam k looks at heading - pi + k*2pi/1080: k = 540 looks along the
	// heading (-x), k = 0 and 1080 behind (+x, the pillar hides the wall).
	EXPECT_NEAR(r[540], 2.0, 1e-9);
	EXPECT_NEAR(r[0], 1.0, 1e-9);
	EXPECT_NEAR(r[1080], 1.0, 1e-9);
	EXPECT_NEAR(r[270], 2.5, 1e-9);  // pi - pi/2: looks +y
}

TEST(CLaserSimulator, observationOrderRangeLimitAndNoise)
{
	const TWorld w = room(10, 6);
	TLaserSimOptions o;
	o.max_range = 5.0;
	o.range_std = 0.01;
	o.right_to_left = false;
	const CLaserSimulator sim(w, o);
	std::mt19937 rng(3);
	mrpt::obs::CObservation2DRangeScan scan;
	sim.simulate({1.8, 3.5, 0}, scan, rng);  // sensor at x = 2.0
	ASSERT_EQ(scan.getScanSize(), 361u);
	EXPECT_FALSE(scan.rightToLeft);
	// right_to_left = false: index 0 is the leftmost beam (+y, 2.5 m).
	EXPECT_NEAR(scan.getScanRange(0), 2.5, 0.05);
	EXPECT_NEAR(scan.getScanRange(360), 3.5, 0.05);
	EXPECT_FALSE(scan.getScanRangeValidity(180));  // 8 m > max_range
	double sum2 = 0;
	int n = 0;
	for (int i = 0; i < 361; i++)
	{
		if (!scan.getScanRangeValidity(i))
			continue;
		const double a = M_PI / 2 - i * M_PI / 360;
		const double e = scan.getScanRange(i) - boxRange(2.0, 3.5, a, 10, 6);
		sum2 += e * e;
		n++;
	}
	ASSERT_GT(n, 200);
	EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.002);
	EXPECT_NEAR(scan.sensorPose.x(), 0.2, 1e-12);
	EXPECT_NEAR(scan.sensorPose.z(), 0.3, 1e-12);
}
