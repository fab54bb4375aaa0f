#include <gvgmap/gvg/geometry.h>
#include <gvgmap/gvg/referenceGrid.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/img/CImage.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace gvgmap::gvg
{
void TReferenceGridOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(max_insert_range_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(update_certainty, double, c, s);
	MRPT_LOAD_CONFIG_VAR(free_threshold, double, c, s);
	MRPT_LOAD_CONFIG_VAR(occupied_threshold, double, c, s);
	MRPT_LOAD_CONFIG_VAR(close_radius_px, int, c, s);
	MRPT_LOAD_CONFIG_VAR(open_radius_px, int, c, s);
	MRPT_LOAD_CONFIG_VAR(margin_m, double, c, s);
	ASSERTMSG_(
	    max_insert_range_m > 0 && margin_m >= 0,
	    mrpt::format(
	        "[%s] max_insert_range_m must be > 0 and margin_m >= 0",
	        s.c_str()));
	ASSERTMSG_(
	    update_certainty > 0.5 && update_certainty < 1,
	    mrpt::format("[%s] update_certainty must be in (0.5, 1)", s.c_str()));
	ASSERTMSG_(
	    occupied_threshold <= free_threshold && free_threshold < 1 &&
	        occupied_threshold > 0,
	    mrpt::format(
	        "[%s] need 0 < occupied_threshold <= free_threshold < 1",
	        s.c_str()));
	ASSERTMSG_(
	    close_radius_px >= 0 && open_radius_px >= 0,
	    mrpt::format("[%s] morphology radii must be >= 0", s.c_str()));
}

void TReferenceGridOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_insert_range_m, "Rays are inserted up to this range [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    update_certainty, "MRPT certainty of one observation (0.5, 1)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    free_threshold, "Free when the free probability exceeds this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    occupied_threshold, "Occupied when the free probability is below");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    close_radius_px, "Closing of the free space [cells]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    open_radius_px, "Opening of the free space [cells]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    margin_m, "Margin around the scanned area [m]");
}

namespace
{
cv::Mat squareKernel(int radius)
{
	return cv::getStructuringElement(
	    cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1));
}

bool beamValid(const TPosedScan& s, size_t i)
{
	if (!s.valid.empty() && !s.valid[i])
		return false;
	const float r = s.ranges[i];
	return std::isfinite(r) && r > 0 && r < s.maxRange;
}

double beamBearing(const TPosedScan& s, size_t i)
{
	const size_t n = s.ranges.size();
	return s.angleFirst + (n > 1 ? s.aperture * i / (n - 1) : 0.0);
}

}  // namespace

cv::Mat1b buildFreeMaskFromScans(
    const std::vector<TPosedScan>& scans, double resolution,
    mrpt::math::TPoint2D& originOut, const TReferenceGridOptions& opts)
{
	ASSERT_(resolution > 0);
	originOut = {0, 0};
	if (scans.empty())
		return {};

	// Bounds of everything the rays touch.
	const double maxR = opts.max_insert_range_m;
	double x0 = std::numeric_limits<double>::max(), y0 = x0;
	double x1 = -x0, y1 = -x0;
	auto extend = [&](double x, double y)
	{
		x0 = std::min(x0, x);
		x1 = std::max(x1, x);
		y0 = std::min(y0, y);
		y1 = std::max(y1, y);
	};
	for (const auto& s : scans)
	{
		ASSERT_(s.valid.empty() || s.valid.size() == s.ranges.size());
		const auto& p = s.robotPose;
		extend(p.x, p.y);
		for (size_t i = 0; i < s.ranges.size(); i++)
		{
			if (!beamValid(s, i))
				continue;
			const double r = std::min<double>(s.ranges[i], maxR);
			const double a = p.phi + beamBearing(s, i);
			extend(p.x + r * std::cos(a), p.y + r * std::sin(a));
		}
	}
	const double m = opts.margin_m + 2 * resolution;
	mrpt::maps::COccupancyGridMap2D grid(
	    static_cast<float>(x0 - m), static_cast<float>(x1 + m),
	    static_cast<float>(y0 - m), static_cast<float>(y1 + m),
	    static_cast<float>(resolution));
	auto& io = grid.insertionOptions;
	io.maxDistanceInsertion = static_cast<float>(maxR);
	io.maxOccupancyUpdateCertainty = static_cast<float>(opts.update_certainty);
	io.maxFreenessUpdateCertainty = 0;  // same as the occupied one
	io.considerInvalidRangesAsFreeSpace = false;
	io.wideningBeamsWithDistance = false;

	mrpt::obs::CObservation2DRangeScan obs;
	for (const auto& s : scans)
	{
		const size_t n = s.ranges.size();
		if (n < 2)
			continue;
		obs.resizeScan(n);
		for (size_t i = 0; i < n; i++)
		{
			const bool ok = beamValid(s, i);
			obs.setScanRange(i, ok ? s.ranges[i] : 0.f);
			obs.setScanRangeValidity(i, ok);
		}
		// COccupancyGridMap2D's ray insertion (MRPT 2.5) spaces the beams by
		// aperture / N and starts at -aperture / 2: choose the aperture and
		// the sensor yaw so that beam i has the bearing of TPosedScan.
		const double step = s.aperture / (n - 1);
		obs.aperture = static_cast<float>(step * n);
		obs.rightToLeft = true;
		obs.maxRange = static_cast<float>(s.maxRange);
		obs.sensorPose =
		    mrpt::poses::CPose3D(0, 0, 0, s.angleFirst + 0.5 * step * n, 0, 0);
		const mrpt::poses::CPose3D pose(
		    s.robotPose.x, s.robotPose.y, 0, s.robotPose.phi, 0, 0);
		grid.insertObservation(obs, pose);
	}

	// Free / occupied masks in the grid frame (row 0 = max y).
	const int W = static_cast<int>(grid.getSizeX());
	const int H = static_cast<int>(grid.getSizeY());
	cv::Mat1b freeMask(H, W, uint8_t(0)), occupied(H, W, uint8_t(0));
	for (int cy = 0; cy < H; cy++)
	{
		uint8_t* f = freeMask.ptr<uint8_t>(H - 1 - cy);
		uint8_t* o = occupied.ptr<uint8_t>(H - 1 - cy);
		for (int cx = 0; cx < W; cx++)
		{
			const float p = grid.getCell(cx, cy);
			if (p > opts.free_threshold)
				f[cx] = 255;
			else if (p < opts.occupied_threshold)
				o[cx] = 255;
		}
	}
	if (opts.close_radius_px > 0)
	{
		cv::morphologyEx(
		    freeMask, freeMask, cv::MORPH_CLOSE,
		    squareKernel(opts.close_radius_px));
		freeMask.setTo(0, occupied);
	}
	if (opts.open_radius_px > 0)
		cv::morphologyEx(
		    freeMask, freeMask, cv::MORPH_OPEN,
		    squareKernel(opts.open_radius_px));
	originOut = {grid.getXMin(), grid.getYMin()};
	return freeMask;
}

cv::Mat1b loadFreeMaskFromPng(const std::string& path, int thresholdFree)
{
	mrpt::img::CImage img;
	if (!img.loadFromFile(path, 0))
		throw std::runtime_error("loadFreeMaskFromPng: cannot read " + path);
	cv::Mat m;
	img.asCvMat(m, mrpt::img::SHALLOW_COPY);
	if (m.depth() != CV_8U)
	{
		// 16-bit pictures: scale to 8 bits so that the threshold keeps its
		// meaning.
		cv::Mat m8;
		m.convertTo(m8, CV_8U, 255.0 / 65535.0);
		m = m8;
	}
	if (m.channels() != 1)
	{
		cv::Mat g;
		cv::cvtColor(
		    m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
		m = g;
	}
	cv::Mat1b out;
	cv::threshold(m, out, thresholdFree, 255, cv::THRESH_BINARY);
	return out;
}

std::vector<TGridJunction> junctionsNearPath(
    const TGridSkeleton& sk, const std::vector<mrpt::math::TPoint2D>& path,
    double maxDist)
{
	ASSERT_(maxDist > 0);
	std::vector<TGridJunction> out;
	if (path.empty())
		return out;

	// Buckets of maxDist x maxDist: a segment is listed in every bucket its
	// bounding box overlaps, so the closest point of any segment within
	// maxDist of a junction lies in the 3x3 buckets around it.
	auto cell = [maxDist](double v)
	{ return static_cast<int64_t>(std::floor(v / maxDist)); };
	auto key = [](int64_t i, int64_t j)
	{ return (i << 32) ^ (j & 0xffffffffLL); };
	std::unordered_map<int64_t, std::vector<size_t>> buckets;
	const size_t nSeg = path.size() > 1 ? path.size() - 1 : 1;
	auto segEnd = [&path](size_t k)
	{ return path[std::min(k + 1, path.size() - 1)]; };
	for (size_t k = 0; k < nSeg; k++)
	{
		const auto& a = path[k];
		const auto b = segEnd(k);
		for (int64_t i = cell(std::min(a.x, b.x));
		     i <= cell(std::max(a.x, b.x)); i++)
			for (int64_t j = cell(std::min(a.y, b.y));
			     j <= cell(std::max(a.y, b.y)); j++)
			{
				auto& v = buckets[key(i, j)];
				if (v.empty() || v.back() != k)
					v.push_back(k);
			}
	}
	for (const auto& jn : sk.junctions)
	{
		const int64_t ci = cell(jn.pos.x), cj = cell(jn.pos.y);
		bool near = false;
		for (int64_t di = -1; di <= 1 && !near; di++)
			for (int64_t dj = -1; dj <= 1 && !near; dj++)
			{
				const auto it = buckets.find(key(ci + di, cj + dj));
				if (it == buckets.end())
					continue;
				for (size_t k : it->second)
					if (distancePointSegment(jn.pos, path[k], segEnd(k)) <=
					    maxDist)
					{
						near = true;
						break;
					}
			}
		if (near)
			out.push_back(jn);
	}
	return out;
}

}  // namespace gvgmap::gvg
