#include <gvgmap/gvg/openSpaces.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

void TOpenSpaceOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(cell_size, double, c, s);
	MRPT_LOAD_CONFIG_VAR(insert_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(insert_rotation_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(free_probability, double, c, s);
	MRPT_LOAD_CONFIG_VAR(simplify, double, c, s);
	ASSERT_GT_(cell_size, 0.0);
	ASSERT_GT_(max_range, 0.0);
	ASSERT_GT_(free_probability, 0.0);
	ASSERT_LT_(free_probability, 0.5);
	ASSERT_GE_(simplify, 0.0);
}

void TOpenSpaceOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(cell_size, "[m] grid of the seen free space");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    insert_distance, "[m] a scan is inserted after this much motion");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    insert_rotation_deg, "[deg] or after this much rotation");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_range, "[m] beams used up to this range");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    free_probability, "cells with a lower occupancy probability are free");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    simplify, "[m] outline tolerance (Douglas-Peucker)");
}

COpenSpaceMapper::COpenSpaceMapper(const TOpenSpaceOptions& o)
    : m_opts(o),
      m_grid(-1.0f, 1.0f, -1.0f, 1.0f, static_cast<float>(o.cell_size))
{
	auto& io = m_grid.insertionOptions;
	io.maxDistanceInsertion = static_cast<float>(o.max_range);
	// Not MRPT's widened beams: they leave arcs of non-free cells inside a
	// hall seen from several places. At 10 m, 0.5 deg beams are 9 cm apart.
	io.wideningBeamsWithDistance = false;
}

bool COpenSpaceMapper::insertScan(
    const mrpt::obs::CObservation2DRangeScan& scan, const TPose2D& robot)
{
	if (m_lastInsert)
	{
		const double d =
		    std::hypot(robot.x - m_lastInsert->x, robot.y - m_lastInsert->y);
		const double a =
		    std::abs(mrpt::math::wrapToPi(robot.phi - m_lastInsert->phi));
		if (d < m_opts.insert_distance &&
		    a < mrpt::DEG2RAD(m_opts.insert_rotation_deg))
			return false;
	}
	m_grid.insertObservation(
	    scan, mrpt::poses::CPose3D(mrpt::poses::CPose2D(robot)));
	const mrpt::poses::CPose2D sensor =
	    mrpt::poses::CPose2D(robot) +
	    mrpt::poses::CPose2D(mrpt::poses::CPose3D(scan.sensorPose));
	for (size_t i = 0; i < scan.getScanSize(); i++)
	{
		const double r = scan.getScanRange(i);
		if (!scan.getScanRangeValidity(i) || !(r > 0) ||
		    r >= m_opts.max_range || r >= scan.maxRange)
			continue;
		const double a = scan.getScanAngle(i);
		double x, y;
		sensor.composePoint(r * std::cos(a), r * std::sin(a), x, y);
		m_walls.insert(wallKey(x, y));
	}
	m_lastInsert = robot;
	m_inserted++;
	return true;
}

uint64_t COpenSpaceMapper::wallKey(double x, double y) const
{
	const auto ix = static_cast<int64_t>(std::floor(x / m_opts.cell_size));
	const auto iy = static_cast<int64_t>(std::floor(y / m_opts.cell_size));
	return (static_cast<uint64_t>(ix) << 32) ^
	       (static_cast<uint64_t>(iy) & 0xffffffffULL);
}

bool COpenSpaceMapper::isWall(double x, double y) const
{
	return m_walls.count(wallKey(x, y)) > 0;
}

bool COpenSpaceMapper::enclosedDeadEnd(
    const mrpt::math::TPoint2D& at, double clearance, double exitBearing) const
{
	constexpr int kEndSectors = 8;  // +-80 deg in steps of 10
	const double step = mrpt::DEG2RAD(10.0);
	const double reach = 1.5 * clearance + 0.3;
	for (int k = -kEndSectors; k <= kEndSectors; k++)
		if (seenFreeRay(
		        at, exitBearing + M_PI + k * step, 0.5 * clearance, reach))
			return false;
	return true;
}

bool COpenSpaceMapper::closedWay(
    const TPoint2D& at, double bearing, double halfFan, double reach) const
{
	const double fanStep = mrpt::DEG2RAD(5.0);
	const double step = 0.5 * m_opts.cell_size;
	for (double a = -halfFan; a <= halfFan + 1e-9; a += fanStep)
	{
		const double c = std::cos(bearing + a), s = std::sin(bearing + a);
		bool hit = false;
		for (double d = step; d <= reach && !hit; d += step)
			hit = isOccupied(at.x + d * c, at.y + d * s);
		if (!hit)
			return false;
	}
	return true;
}

bool COpenSpaceMapper::seenFreeRay(
    const TPoint2D& p, double bearing, double d0, double d1) const
{
	// Half a cell: a cell the ray only clips at a corner may be missed.
	const double step = 0.5 * m_opts.cell_size;
	const double c = std::cos(bearing), s = std::sin(bearing);
	for (double d = d0; d <= d1; d += step)
		if (!isFree(p.x + d * c, p.y + d * s))
			return false;
	return true;
}

bool COpenSpaceMapper::seenFreeBand(
    const TPoint2D& p, double bearing, double d0, double d1,
    double halfWidth) const
{
	const int n = static_cast<int>(std::ceil(halfWidth / m_opts.cell_size));
	const double side = n > 0 ? halfWidth / n : 0;
	const TPoint2D normal(-std::sin(bearing), std::cos(bearing));
	for (int k = -n; k <= n; k++)
		if (!seenFreeRay(p + normal * (k * side), bearing, d0, d1))
			return false;
	return true;
}

std::optional<float> COpenSpaceMapper::cellValue(double x, double y) const
{
	const int cx = m_grid.x2idx(static_cast<float>(x));
	const int cy = m_grid.y2idx(static_cast<float>(y));
	if (cx < 0 || cy < 0 || cx >= static_cast<int>(m_grid.getSizeX()) ||
	    cy >= static_cast<int>(m_grid.getSizeY()))
		return std::nullopt;
	return m_grid.getCell(cx, cy);
}

bool COpenSpaceMapper::isOccupied(double x, double y) const
{
	const auto v = cellValue(x, y);
	return v && *v < m_opts.free_probability;
}

bool COpenSpaceMapper::isFree(double x, double y) const
{
	const auto v = cellValue(x, y);
	return v && *v > 1.0 - m_opts.free_probability && !isWall(x, y);
}

namespace
{
// One cell of padding around the grid: the distance transform then sees
// the border as non-free.
constexpr int kPad = 1;

double signedArea(const std::vector<TPoint2D>& poly)
{
	double a = 0;
	for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
		a += poly[j].x * poly[i].y - poly[i].x * poly[j].y;
	return 0.5 * a;
}
}  // namespace

void COpenSpaceMapper::recordOpenSpaces(TGvgGraph& g, double discRadius) const
{
	g.openSpaces.clear();
	for (auto& n : g.nodes)
		n.openSpace = -1;
	if (m_inserted == 0)
		return;

	const double res = m_grid.getResolution();
	const int W = static_cast<int>(m_grid.getSizeX());
	const int H = static_cast<int>(m_grid.getSizeY());
	// Row r of the mask is grid row r - kPad (y up, like the grid). MRPT's
	// getCell() is the probability of the cell being free.
	const double freeAbove = 1.0 - m_opts.free_probability;
	cv::Mat1b freeMask = cv::Mat1b::zeros(H + 2 * kPad, W + 2 * kPad);
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++)
			if (m_grid.getCell(x, y) > freeAbove)
				freeMask(y + kPad, x + kPad) = 255;

	// Opening by a disc: the centres where it fits, grown by its radius.
	const double rCells = discRadius / res;
	cv::Mat1f toObstacle;
	cv::distanceTransform(
	    freeMask, toObstacle, cv::DIST_L2, cv::DIST_MASK_PRECISE);
	const cv::Mat1b notCentre = toObstacle < rCells;
	cv::Mat1f toCentre;
	cv::distanceTransform(
	    notCentre, toCentre, cv::DIST_L2, cv::DIST_MASK_PRECISE);
	const cv::Mat1b opened = (toCentre <= rCells) & freeMask;
	cv::Mat1i labels;
	cv::connectedComponents(opened, labels, 8, CV_32S);

	const auto cellOf = [&](const TPoint2D& p)
	{
		return cv::Point(
		    m_grid.x2idx(static_cast<float>(p.x)) + kPad,
		    m_grid.y2idx(static_cast<float>(p.y)) + kPad);
	};
	const auto inside = [&](const cv::Point& c)
	{ return c.x >= 0 && c.y >= 0 && c.x < labels.cols && c.y < labels.rows; };
	const auto pointOf = [&](const cv::Point& c)
	{
		return TPoint2D(
		    m_grid.getXMin() + (c.x - kPad + 0.5) * res,
		    m_grid.getYMin() + (c.y - kPad + 0.5) * res);
	};

	// Label -> open_space nodes in it (the node's cell, else the nearest
	// labelled cell within the disc radius).
	std::map<int, std::vector<uint32_t>> members;
	const int reach = static_cast<int>(std::ceil(rCells));
	for (const auto& n : g.nodes)
	{
		if (n.type != laser::TMeetPointType::OpenSpace)
			continue;
		const cv::Point c = cellOf({n.pose.x, n.pose.y});
		int best = 0;
		double bestD = std::numeric_limits<double>::infinity();
		for (int dy = -reach; dy <= reach; dy++)
			for (int dx = -reach; dx <= reach; dx++)
			{
				const cv::Point q(c.x + dx, c.y + dy);
				const double d = std::hypot(dx, dy);
				if (d > rCells || d >= bestD || !inside(q) ||
				    labels(q.y, q.x) == 0)
					continue;
				best = labels(q.y, q.x);
				bestD = d;
			}
		if (best > 0)
			members[best].push_back(n.id);
	}

	for (const auto& [label, nodes] : members)
	{
		TOpenSpace os;
		os.id = static_cast<uint32_t>(g.openSpaces.size());
		os.nodes = nodes;
		os.anchor = nodes.front();
		const cv::Mat1b region = labels == label;
		os.area = cv::countNonZero(region) * res * res;

		const mrpt::poses::CPose2D anchor(g.nodes[os.anchor].pose);
		std::vector<std::vector<cv::Point>> contours;
		std::vector<cv::Vec4i> hierarchy;
		cv::findContours(
		    region, contours, hierarchy, cv::RETR_CCOMP,
		    cv::CHAIN_APPROX_SIMPLE);
		for (size_t i = 0; i < contours.size(); i++)
		{
			std::vector<cv::Point> simple;
			cv::approxPolyDP(contours[i], simple, m_opts.simplify / res, true);
			std::vector<TPoint2D> poly;
			for (const auto& c : simple)
			{
				TPoint2D local;
				const TPoint2D p = pointOf(c);
				anchor.inverseComposePoint(p.x, p.y, local.x, local.y);
				poly.push_back(local);
			}
			const bool outer = hierarchy[i][3] < 0;
			if (!outer && std::abs(signedArea(poly)) < 4 * res * res)
				continue;  // a few unseen cells, no obstacle to draw
			// Outline counter-clockwise, holes clockwise.
			if ((signedArea(poly) < 0) == outer)
				std::reverse(poly.begin(), poly.end());
			// One region: one outer contour (8-connected, like the labels).
			if (outer)
				os.outline = std::move(poly);
			else
				os.holes.push_back(std::move(poly));
		}
		for (uint32_t id : nodes)
			g.nodes[id].openSpace = static_cast<int32_t>(os.id);
		g.openSpaces.push_back(std::move(os));
	}
}

}  // namespace gvgmap::gvg
