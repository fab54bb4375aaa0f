/* The refined circle events (refinedCircles.h) against Boost's own
 * builder: the same Voronoi diagram, vertex by vertex, on scan-like site
 * sets. */
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "refinedCircles.h"

namespace
{
namespace bp = boost::polygon;
using IPoint = bp::point_data<int>;
using ISegment = bp::segment_data<int>;

struct TSites
{
	std::vector<IPoint> points;
	std::vector<ISegment> segments;
};

/** A laser-scan-like scene in integer mm: a star-shaped room outline
 * (random ranges at increasing bearings, so its pieces never cross), cut
 * into wall pieces at range gaps; some pieces share their end points, some
 * are single returns; a few isolated returns (clutter) inside. */
TSites scanLikeScene(std::mt19937& rng)
{
	std::uniform_real_distribution<double> range(1.5, 7.0), u(0, 1);
	TSites s;
	const int n = 40;
	std::vector<IPoint> outline;
	double r = range(rng);
	for (int i = 0; i < n; i++)
	{
		if (u(rng) < 0.25)
			r = range(rng);  // a new wall
		else                 // the same one, bending
			r = std::clamp(r * (1 + 0.1 * (u(rng) - 0.5)), 1.5, 7.0);
		const double a = -1.5 + 3.0 * i / (n - 1);
		outline.emplace_back(
		    static_cast<int>(std::lround(1000 * r * std::cos(a))),
		    static_cast<int>(std::lround(1000 * r * std::sin(a))));
	}
	for (int i = 0; i + 1 < n; i++)
	{
		const double roll = u(rng);
		if (roll < 0.6)
			s.segments.emplace_back(outline[i], outline[i + 1]);
		else if (roll < 0.8)
			s.points.push_back(outline[i]);
	}
	for (int i = 0; i < 4; i++)
	{
		const double a = -1.2 + 2.4 * u(rng), d = 0.3 + 0.9 * u(rng);
		s.points.emplace_back(
		    static_cast<int>(std::lround(1000 * d * std::cos(a))),
		    static_cast<int>(std::lround(1000 * d * std::sin(a))));
	}
	// Points must differ from each other and from segment end points.
	std::vector<IPoint> ends;
	for (const auto& g : s.segments)
	{
		ends.push_back(g.low());
		ends.push_back(g.high());
	}
	std::vector<IPoint> kept;
	for (const auto& p : s.points)
		if (std::find(ends.begin(), ends.end(), p) == ends.end() &&
		    std::find(kept.begin(), kept.end(), p) == kept.end())
			kept.push_back(p);
	s.points = kept;
	return s;
}

template <typename Builder>
std::vector<std::array<double, 2>> vertices(const TSites& s)
{
	Builder b;
	bp::insert(s.points.begin(), s.points.end(), &b);
	bp::insert(s.segments.begin(), s.segments.end(), &b);
	bp::voronoi_diagram<double> vd;
	b.construct(&vd);
	std::vector<std::array<double, 2>> v;
	for (const auto& x : vd.vertices())
		v.push_back({x.x(), x.y()});
	std::sort(v.begin(), v.end());
	return v;
}
}  // namespace

TEST(refinedCircles, sameDiagramAsBoostOnScanLikeScenes)
{
	std::mt19937 rng(7);
	size_t total = 0;
	for (int scene = 0; scene < 300; scene++)
	{
		const auto s = scanLikeScene(rng);
		const auto boost = vertices<bp::default_voronoi_builder>(s);
		const auto ours = vertices<gvgmap::gvg::TRefinedVoronoiBuilder>(s);
		ASSERT_EQ(ours.size(), boost.size()) << "scene " << scene;
		// Each vertex of ours is one of Boost's (sorted, vertices nearly
		// equal in x may swap places: the nearest within a few along).
		for (size_t i = 0; i < ours.size(); i++)
		{
			double nearest = 1e9;
			for (size_t j = i >= 3 ? i - 3 : 0;
			     j < std::min(boost.size(), i + 4); j++)
				nearest = std::min(
				    nearest,
				    std::hypot(
				        ours[i][0] - boost[j][0], ours[i][1] - boost[j][1]));
			// 8 ulps of the site coordinates (~7000 mm) are 1e-11 mm.
			ASSERT_LT(nearest, 1e-8) << "scene " << scene << " vertex " << i;
		}
		total += ours.size();
	}
	EXPECT_GT(total, 300u * 40);  // every scene has a real diagram
}

TEST(refinedCircles, refinesAPointSegmentSegmentCircleToItsExactValue)
{
	// A point between a wall (y = 0) and a wall (x = 0): the circle through
	// (1000, 600) touching both axes has its centre at (r, r) with
	// (1000 - r)^2 + (600 - r)^2 = r^2, r = 1600 - sqrt(1600^2 - 1360000).
	const double r = 1600 - std::sqrt(1600.0 * 1600.0 - 1360000.0);
	namespace rf = gvgmap::gvg::refined;
	const rf::TSite p(1000, 600);
	const rf::TSite wallX(0, 0, 3000, 0), wallY(0, 3000, 0, 0);
	// A rough estimate, as Boost's double evaluation gives it.
	rf::TCircle c(r * (1 + 1e-9), r * (1 - 1e-9), 2 * r);
	const std::array<rf::TConstraint, 3> cs{
	    rf::pointConstraint(p), rf::lineConstraint(wallX, c.x(), c.y()),
	    rf::lineConstraint(wallY, c.x(), c.y())};
	ASSERT_TRUE(rf::refine(cs, c, true, true, true));
	EXPECT_NEAR(c.x(), r, 1e-12 * r);
	EXPECT_NEAR(c.y(), r, 1e-12 * r);
	EXPECT_NEAR(c.lower_x(), 2 * r, 2e-12 * r);
	// Too rough an estimate (another root's side of the way): refused.
	rf::TCircle far(4000, 4000, 8000);
	EXPECT_FALSE(rf::refine(cs, far, true, true, true));
}
