#include <gtest/gtest.h>
#include <gvgmap/gvg/referenceGrid.h>
#include <mrpt/img/CImage.h>
#include <mrpt/io/zip.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/system/filesystem.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

using gvgmap::gvg::buildFreeMaskFromScans;
using gvgmap::gvg::computeGridSkeleton;
using gvgmap::gvg::gridCellCentre;
using gvgmap::gvg::junctionsNearPath;
using gvgmap::gvg::TGridJunction;
using gvgmap::gvg::TGridSkeleton;
using gvgmap::gvg::TPosedScan;
using gvgmap::gvg::TReferenceGridOptions;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
struct TWall
{
	TPoint2D a, b;
};

/** A scan of n beams over `aperture` from pose p, first beam at
 * angleFirst, ranges to the nearest wall (maxRange when none). */
TPosedScan simulate(
    const std::vector<TWall>& walls, const TPose2D& p, int n,
    double aperture = M_PI, double angleFirst = -M_PI / 2)
{
	TPosedScan s;
	s.robotPose = p;
	s.aperture = aperture;
	s.angleFirst = angleFirst;
	s.maxRange = 80;
	for (int i = 0; i < n; i++)
	{
		const double a = p.phi + angleFirst + aperture * i / (n - 1);
		const double dx = std::cos(a), dy = std::sin(a);
		double best = s.maxRange;
		for (const auto& w : walls)
		{
			const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
			const double den = dx * ey - dy * ex;
			if (std::abs(den) < 1e-12)
				continue;
			const double fx = w.a.x - p.x, fy = w.a.y - p.y;
			const double t = (fx * ey - fy * ex) / den;
			const double u = (fx * dy - fy * dx) / den;
			if (t > 0 && u >= 0 && u <= 1)
				best = std::min(best, t);
		}
		s.ranges.push_back(static_cast<float>(best));
	}
	return s;
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0)
{
	return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/** FLASER lines of a CARMEN log: n r1..rn x y theta odom_x odom_y odom_theta
 * timestamp host logger_timestamp, 180 deg, first beam at -90 deg. */
std::vector<TPosedScan> readCarmenLog(const std::string& path)
{
	std::vector<uint8_t> buf;
	if (!mrpt::io::zip::decompress_gz_file(path, buf))
		return {};
	std::vector<TPosedScan> scans;
	std::istringstream in(std::string(buf.begin(), buf.end()));
	std::string line;
	while (std::getline(in, line))
	{
		if (line.compare(0, 7, "FLASER ") != 0)
			continue;
		const char* p = line.c_str() + 7;
		char* end = nullptr;
		const long n = std::strtol(p, &end, 10);
		if (end == p || n < 2)
			continue;
		p = end;
		TPosedScan s;
		s.ranges.resize(n);
		for (long i = 0; i < n; i++)
		{
			s.ranges[i] = std::strtof(p, &end);
			p = end;
		}
		s.robotPose.x = std::strtod(p, &end);
		p = end;
		s.robotPose.y = std::strtod(p, &end);
		p = end;
		s.robotPose.phi = std::strtod(p, &end);
		if (end == p)
			continue;  // truncated line
		s.aperture = M_PI;
		s.angleFirst = -M_PI / 2;
		s.maxRange = 80;  // "no echo" readings are 81.83 / 81.91
		scans.push_back(std::move(s));
	}
	return scans;
}

/** Free mask in grey/white, skeleton red, junctions near the path green,
 * other junctions orange, path light blue. */
void saveDebugPicture(
    const std::string& file, const cv::Mat1b& freeMask, const TGridSkeleton& sk,
    const std::vector<TPoint2D>& path, const std::vector<TGridJunction>& near)
{
	cv::Mat3b img(freeMask.size(), cv::Vec3b(70, 70, 70));
	img.setTo(cv::Vec3b(255, 255, 255), freeMask);
	auto px = [&](const TPoint2D& p)
	{
		return cv::Point(
		    static_cast<int>((p.x - sk.origin.x) / sk.resolution),
		    freeMask.rows - 1 -
		        static_cast<int>((p.y - sk.origin.y) / sk.resolution));
	};
	for (size_t i = 1; i < path.size(); i++)
		cv::line(img, px(path[i - 1]), px(path[i]), cv::Scalar(255, 200, 120));
	img.setTo(cv::Vec3b(0, 0, 255), sk.skeleton);
	for (const auto& j : sk.junctions)
		cv::circle(img, px(j.pos), 7, cv::Scalar(0, 140, 255), 1);
	for (const auto& j : near)
		cv::circle(img, px(j.pos), 7, cv::Scalar(0, 160, 0), 2);
	mrpt::system::createDirectory(GVGMAP_BINARY_DIR "/test-output");
	mrpt::img::CImage(img, mrpt::img::DEEP_COPY).saveToFile(file);
}

struct TCarmenResult
{
	size_t scans = 0, junctions = 0, nearPath = 0;
	int rows = 0, cols = 0;
	double msParse = 0, msGrid = 0;
	double localMeanMs = 0, localMeanJunctions = 0;
	TGridSkeleton sk;
};

TCarmenResult runCarmen(const std::string& name)
{
	TCarmenResult r;
	const std::string log =
	    GVGMAP_SHARED_DIR "/datasets/carmen/" + name + "-corrected.log.gz";
	if (!mrpt::system::fileExists(log))
		return r;
	auto t0 = Clock::now();
	const auto scans = readCarmenLog(log);
	r.msParse = msSince(t0);
	r.scans = scans.size();
	t0 = Clock::now();
	TPoint2D origin;
	const cv::Mat1b freeMask = buildFreeMaskFromScans(scans, 0.05, origin);
	r.msGrid = msSince(t0);
	r.rows = freeMask.rows;
	r.cols = freeMask.cols;
	r.sk = computeGridSkeleton(freeMask, 0.05, origin);
	r.junctions = r.sk.junctions.size();
	std::vector<TPoint2D> path;
	for (const auto& s : scans)
		path.emplace_back(s.robotPose.x, s.robotPose.y);
	const auto near = junctionsNearPath(r.sk, path, 1.5);
	r.nearPath = near.size();
	saveDebugPicture(
	    GVGMAP_BINARY_DIR "/test-output/" + name + "_reference.png", freeMask,
	    r.sk, path, near);

	// The local Voronoi baseline on (up to 1000 of) the scans.
	gvgmap::gvg::TGridSkeletonTiming sum;
	size_t nLocal = 0, localJunctions = 0;
	const size_t stride = 1 + scans.size() / 1000;
	for (size_t k = 0; k < scans.size(); k += stride)
	{
		const auto& s = scans[k];
		std::vector<TPoint2D> pts;
		for (size_t i = 0; i < s.ranges.size(); i++)
		{
			if (!(s.ranges[i] > 0 && s.ranges[i] < s.maxRange))
				continue;
			const double a =
			    s.angleFirst + s.aperture * i / (s.ranges.size() - 1);
			pts.emplace_back(
			    s.ranges[i] * std::cos(a), s.ranges[i] * std::sin(a));
		}
		const auto local = gvgmap::gvg::computeLocalGridSkeleton(pts);
		sum.rasterise += local.timing.rasterise;
		sum.distance += local.timing.distance;
		sum.thinning += local.timing.thinning;
		sum.pruning += local.timing.pruning;
		sum.junctions += local.timing.junctions;
		localJunctions += local.junctions.size();
		nLocal++;
	}
	r.localMeanMs = sum.total() * 1e3 / nLocal;
	r.localMeanJunctions = static_cast<double>(localJunctions) / nLocal;
	std::cout << name << " local 200x200 grids, mean of " << nLocal
	          << " scans: raster " << sum.rasterise * 1e3 / nLocal
	          << " ms, distance " << sum.distance * 1e3 / nLocal
	          << " ms, thinning " << sum.thinning * 1e3 / nLocal
	          << " ms, pruning " << sum.pruning * 1e3 / nLocal
	          << " ms, junctions " << sum.junctions * 1e3 / nLocal
	          << " ms, total " << r.localMeanMs << " ms | "
	          << r.localMeanJunctions << " junctions per scan\n";

	const auto& t = r.sk.timing;
	std::cout << name << ": " << r.scans << " scans, grid " << r.cols << "x"
	          << r.rows << " | parse " << r.msParse << " ms, occupancy grid "
	          << r.msGrid << " ms, distance " << t.distance * 1e3
	          << " ms, thinning " << t.thinning * 1e3 << " ms, pruning "
	          << t.pruning * 1e3 << " ms, junctions " << t.junctions * 1e3
	          << " ms | junctions " << r.junctions << ", near path "
	          << r.nearPath << "\n";
	return r;
}

}  // namespace

TEST(referenceGrid, straightCorridorLog)
{
	// Corridor y in [0, 2], x in [-1, 21], closed ends; the robot drives
	// along y = 1 there and back.
	const std::vector<TWall> walls = {
	    {{-1, 0}, {21, 0}},
	    {{-1, 2}, {21, 2}},
	    {{-1, 0}, {-1, 2}},
	    {{21, 0}, {21, 2}}};
	std::vector<TPosedScan> scans;
	for (int k = 0; k <= 80; k++)
		scans.push_back(simulate(walls, {0.25 * k, 1.0, 0.0}, 181));
	for (int k = 80; k >= 0; k--)
		scans.push_back(simulate(walls, {0.25 * k, 1.0, M_PI}, 181));

	TPoint2D origin;
	const cv::Mat1b m = buildFreeMaskFromScans(scans, 0.05, origin);
	ASSERT_FALSE(m.empty());
	// The grid covers the corridor plus the 1 m margin.
	EXPECT_LT(origin.x, -1.9);
	EXPECT_GT(origin.x, -2.3);
	EXPECT_LT(origin.y, -0.9);
	int interior = 0, interiorFree = 0, wallLow = 0, wallHigh = 0;
	for (int r = 0; r < m.rows; r++)
		for (int c = 0; c < m.cols; c++)
		{
			const TPoint2D p = gridCellCentre(c, r, m.rows, 0.05, origin);
			const bool free = m(r, c) != 0;
			if (p.x > -0.9 && p.x < 20.9 && p.y > 0.1 && p.y < 1.9)
			{
				interior++;
				interiorFree += free;
			}
			// Nothing beyond the walls is free.
			if (p.y < -0.03 || p.y > 2.03 || p.x < -1.03 || p.x > 21.03)
				EXPECT_FALSE(free) << "(" << p.x << ", " << p.y << ")";
			if (p.x > 0 && p.x < 20 && std::abs(p.y) < 0.025 && !free)
				wallLow++;
			if (p.x > 0 && p.x < 20 && std::abs(p.y - 2) < 0.025 && !free)
				wallHigh++;
		}
	EXPECT_GT(interiorFree, 0.9 * interior);
	// The wall rows are not free along the whole corridor (400 columns).
	EXPECT_GE(wallLow, 395);
	EXPECT_GE(wallHigh, 395);

	// Its skeleton: one centred line, no junction.
	const TGridSkeleton sk = computeGridSkeleton(m, 0.05, origin);
	EXPECT_TRUE(sk.junctions.empty());
	EXPECT_GT(cv::countNonZero(sk.skeleton), 300);
}

TEST(referenceGrid, beamBearingsOfASingleScan)
{
	// A long wall 3 m in front of a turned robot: no free cell lies beyond
	// it, even for the oblique beams (a beam spacing of aperture / N
	// instead of aperture / (N - 1) would put them 8-17 cm too far).
	const TPose2D pose(1.0, 2.0, 0.4);
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	// Wall x' = 3 in the robot frame, y' in [-20, 20].
	auto toWorld = [&](double xr, double yr)
	{ return TPoint2D(pose.x + c * xr - s * yr, pose.y + s * xr + c * yr); };
	const std::vector<TWall> walls = {{toWorld(3, -20), toWorld(3, 20)}};
	const TPosedScan scan = simulate(walls, pose, 181);
	TReferenceGridOptions o;
	o.close_radius_px = 0;
	o.open_radius_px = 0;
	TPoint2D origin;
	const cv::Mat1b m = buildFreeMaskFromScans({scan}, 0.05, origin, o);
	int nFree = 0;
	double maxAhead = -1e9;
	for (int r = 0; r < m.rows; r++)
		for (int cc = 0; cc < m.cols; cc++)
		{
			if (!m(r, cc))
				continue;
			nFree++;
			const TPoint2D p = gridCellCentre(cc, r, m.rows, 0.05, origin);
			const double xr = c * (p.x - pose.x) + s * (p.y - pose.y);
			maxAhead = std::max(maxAhead, xr);
		}
	EXPECT_GT(nFree, 1000);
	EXPECT_LT(maxAhead, 3.036);  // half a cell diagonal
	EXPECT_GT(maxAhead, 2.9);
}

TEST(referenceGrid, rangesBeyondInsertionAndInvalidBeams)
{
	// A beam of 30 m frees cells up to max_insert_range_m only; invalid
	// beams and "no echo" readings free nothing.
	TPosedScan s;
	s.robotPose = {0, 0, 0};
	s.aperture = 0.02;
	s.angleFirst = -0.01;
	s.ranges = {30.f, 30.f, 30.f};
	TReferenceGridOptions o;
	o.max_insert_range_m = 5;
	o.close_radius_px = 0;
	o.open_radius_px = 0;
	TPoint2D origin;
	cv::Mat1b m = buildFreeMaskFromScans({s}, 0.05, origin, o);
	double maxX = 0;
	for (int r = 0; r < m.rows; r++)
		for (int c = 0; c < m.cols; c++)
			if (m(r, c))
				maxX = std::max(
				    maxX, gridCellCentre(c, r, m.rows, 0.05, origin).x);
	EXPECT_NEAR(maxX, 4.95, 0.06);

	s.valid = {false, false, false};
	m = buildFreeMaskFromScans({s}, 0.05, origin, o);
	EXPECT_EQ(cv::countNonZero(m), 0);
	s.valid.clear();
	s.ranges = {81.9f, 81.9f, 81.9f};  // >= maxRange (80)
	m = buildFreeMaskFromScans({s}, 0.05, origin, o);
	EXPECT_EQ(cv::countNonZero(m), 0);
	EXPECT_TRUE(buildFreeMaskFromScans({}, 0.05, origin, o).empty());
}

TEST(referenceGrid, junctionsNearAPolyline)
{
	TGridSkeleton sk;
	auto add = [&sk](double x, double y)
	{
		TGridJunction j;
		j.pos = {x, y};
		j.degree = 3;
		sk.junctions.push_back(j);
	};
	add(5, 0.9);     // 0.9 from the middle of the single segment: in
	add(5, 1.1);     // out
	add(-0.5, 0.5);  // 0.707 from the first end: in
	add(11, 0);      // exactly 1.0 beyond the last end: in
	add(12, 0);      // out
	const auto near = junctionsNearPath(sk, {{0, 0}, {10, 0}}, 1.0);
	ASSERT_EQ(near.size(), 3u);
	EXPECT_DOUBLE_EQ(near[0].pos.y, 0.9);
	EXPECT_DOUBLE_EQ(near[1].pos.x, -0.5);
	EXPECT_DOUBLE_EQ(near[2].pos.x, 11);
	// A single pose is a point.
	EXPECT_EQ(junctionsNearPath(sk, {{5, 0}}, 1.0).size(), 1u);
	EXPECT_TRUE(junctionsNearPath(sk, {}, 1.0).empty());
}

TEST(referenceGrid, junctionsNearPathAgreesWithBruteForce)
{
	auto& rng = mrpt::random::getRandomGenerator();
	rng.randomize(1234);
	std::vector<TPoint2D> path;
	TPoint2D p(0, 0);
	for (int i = 0; i < 5000; i++)
	{
		p.x += rng.drawGaussian1D(0, 0.1);
		p.y += rng.drawGaussian1D(0, 0.1);
		path.push_back(p);
	}
	path.push_back({30, 30});  // one long jump
	TGridSkeleton sk;
	for (int i = 0; i < 2000; i++)
	{
		TGridJunction j;
		j.pos = {rng.drawUniform(-20, 40), rng.drawUniform(-20, 40)};
		sk.junctions.push_back(j);
	}
	const auto t0 = Clock::now();
	const auto near = junctionsNearPath(sk, path, 1.5);
	const double ms = msSince(t0);
	size_t brute = 0;
	for (const auto& j : sk.junctions)
	{
		bool in = false;
		for (size_t k = 0; k + 1 < path.size() && !in; k++)
		{
			const TPoint2D a = path[k], b = path[k + 1];
			const double ex = b.x - a.x, ey = b.y - a.y;
			double t = ((j.pos.x - a.x) * ex + (j.pos.y - a.y) * ey) /
			           (ex * ex + ey * ey);
			t = std::clamp(t, 0.0, 1.0);
			in = std::hypot(j.pos.x - a.x - t * ex, j.pos.y - a.y - t * ey) <=
			     1.5;
		}
		brute += in;
	}
	EXPECT_EQ(near.size(), brute);
	EXPECT_GT(brute, 10u);
	std::cout << "junctionsNearPath: 5001 poses x 2000 junctions in " << ms
	          << " ms\n";
}

TEST(referenceGrid, loadFreeMaskFromPng)
{
	const std::string dir = GVGMAP_SHARED_DIR "/datasets/maps/";
	if (!mrpt::system::fileExists(dir + "lab_intel.png"))
		GTEST_SKIP() << "missing " << dir;
	// Grey + alpha picture, free = 255.
	const cv::Mat1b m = gvgmap::gvg::loadFreeMaskFromPng(dir + "lab_intel.png");
	EXPECT_EQ(m.cols, 763);
	EXPECT_EQ(m.rows, 708);
	EXPECT_EQ(cv::countNonZero(m), 308915);
	// Grey picture, free = 254, unknown = 205.
	const cv::Mat1b f =
	    gvgmap::gvg::loadFreeMaskFromPng(dir + "Freiburg79_scan.png");
	EXPECT_EQ(f.cols, 800);
	EXPECT_EQ(f.rows, 544);
	EXPECT_EQ(cv::countNonZero(f), 128193);
	EXPECT_EQ(
	    cv::countNonZero(
	        gvgmap::gvg::loadFreeMaskFromPng(dir + "Freiburg79_scan.png", 254)),
	    0);
	EXPECT_ANY_THROW(gvgmap::gvg::loadFreeMaskFromPng("/nonexistent.png"));
}

TEST(referenceGrid, labIntelMapSkeleton)
{
	// The floor plan of the Intel lab (0.05 m pixels): full-map timing of
	// the grid baseline (EVG-THIN: 113 to 120 ms here, references.md).
	const std::string f = GVGMAP_SHARED_DIR "/datasets/maps/lab_intel.png";
	if (!mrpt::system::fileExists(f))
		GTEST_SKIP() << "missing " << f;
	const cv::Mat1b m = gvgmap::gvg::loadFreeMaskFromPng(f);
	std::vector<TGridSkeleton> runs;
	for (int i = 0; i < 7; i++)
		runs.push_back(computeGridSkeleton(m, 0.05, {0, 0}));
	auto median = [&runs](auto field)
	{
		std::vector<double> v;
		for (const auto& r : runs)
			v.push_back(field(r.timing) * 1e3);
		std::sort(v.begin(), v.end());
		return v[v.size() / 2];
	};
	const TGridSkeleton& sk = runs.back();
	std::cout << "lab_intel.png 763x708 (median of 7): distance "
	          << median([](auto& t) { return t.distance; }) << " ms, thinning "
	          << median([](auto& t) { return t.thinning; }) << " ms, pruning "
	          << median([](auto& t) { return t.pruning; }) << " ms, junctions "
	          << median([](auto& t) { return t.junctions; }) << " ms, total "
	          << median([](auto& t) { return t.total(); }) << " ms | "
	          << sk.junctions.size() << " junctions, " << sk.endpoints.size()
	          << " leaves\n";
	saveDebugPicture(
	    GVGMAP_BINARY_DIR "/test-output/lab_intel_skeleton.png", m, sk, {}, {});
	for (const auto& r : runs)
		EXPECT_EQ(r.junctions.size(), sk.junctions.size());  // deterministic
	EXPECT_GE(sk.junctions.size(), 25u);
	EXPECT_LE(sk.junctions.size(), 45u);
}

TEST(referenceGrid, intelCarmenLog)
{
	const TCarmenResult r = runCarmen("intel");
	if (r.scans == 0)
		GTEST_SKIP() << "intel-corrected.log.gz not in " GVGMAP_SHARED_DIR;
	EXPECT_EQ(r.scans, 910u);
	// intel_reference.png: the corridor loop, its side corridors and the
	// doors of the offices, plus furniture loops in the offices the robot
	// entered: 53 junctions with the default options (57 in the map).
	EXPECT_GE(r.nearPath, 40u);
	EXPECT_LE(r.nearPath, 70u);
	EXPECT_LE(r.nearPath, r.junctions);
	EXPECT_LT(r.localMeanMs, 20.0);
}

TEST(referenceGrid, freiburg079CarmenLog)
{
	const TCarmenResult r = runCarmen("freiburg-079");
	if (r.scans == 0)
		GTEST_SKIP()
		    << "freiburg-079-corrected.log.gz not in " GVGMAP_SHARED_DIR;
	EXPECT_EQ(r.scans, 4791u);
	// freiburg-079_reference.png: one long corridor with the doors of the
	// offices on both sides, and cluttered offices: 60 junctions with the
	// default options (64 in the map).
	EXPECT_GE(r.nearPath, 45u);
	EXPECT_LE(r.nearPath, 80u);
	EXPECT_LE(r.nearPath, r.junctions);
	EXPECT_LT(r.localMeanMs, 20.0);
}
