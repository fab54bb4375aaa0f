#include <gvgmap/sim/freeSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gvgmap::sim
{
using mrpt::math::TPoint2D;

cv::Point TWorldRaster::cellOf(const TPoint2D& p) const
{
	return {
	    static_cast<int>(std::floor((p.x - origin.x) / resolution)),
	    static_cast<int>(std::floor((p.y - origin.y) / resolution))};
}

bool TWorldRaster::maskAt(const cv::Mat1b& mask, const TPoint2D& p) const
{
	const cv::Point c = cellOf(p);
	return contains(c.x, c.y) && mask(c.y, c.x) != 0;
}

namespace
{
// Marks every cell the segment a-b (in cell units) passes through; where it
// passes exactly through a cell corner both side cells are marked, so the
// trace is 4-connected.
void markSupercover(cv::Mat1b& m, double ax, double ay, double bx, double by)
{
	auto mark = [&](int c, int r)
	{
		if (c >= 0 && r >= 0 && c < m.cols && r < m.rows)
			m(r, c) = 255;
	};
	int cx = static_cast<int>(std::floor(ax)),
	    cy = static_cast<int>(std::floor(ay));
	const int ex = static_cast<int>(std::floor(bx)),
	          ey = static_cast<int>(std::floor(by));
	mark(cx, cy);
	const double dx = bx - ax, dy = by - ay;
	const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
	constexpr double inf = std::numeric_limits<double>::infinity();
	// Parameter t in [0,1] at which the next vertical / horizontal grid line
	// is crossed, and the parameter step between two such lines.
	double tMaxX = dx != 0 ? ((sx > 0 ? cx + 1 : cx) - ax) / dx : inf;
	double tMaxY = dy != 0 ? ((sy > 0 ? cy + 1 : cy) - ay) / dy : inf;
	const double tDx = dx != 0 ? std::abs(1.0 / dx) : inf;
	const double tDy = dy != 0 ? std::abs(1.0 / dy) : inf;
	const int maxSteps = std::abs(ex - cx) + std::abs(ey - cy) + 2;
	for (int i = 0; i < maxSteps && (cx != ex || cy != ey); i++)
	{
		if (std::abs(tMaxX - tMaxY) < 1e-12)
		{
			mark(cx + sx, cy);
			mark(cx, cy + sy);
			cx += sx;
			cy += sy;
			tMaxX += tDx;
			tMaxY += tDy;
		}
		else if (tMaxX < tMaxY)
		{
			cx += sx;
			tMaxX += tDx;
		}
		else
		{
			cy += sy;
			tMaxY += tDy;
		}
		if (std::min(tMaxX, tMaxY) > 1 + 1e-9 && (cx != ex || cy != ey))
		{
			// Rounding left us short of the end cell: finish straight.
			mark(cx, cy);
			break;
		}
		mark(cx, cy);
	}
	mark(ex, ey);
}

// Euclidean distance [cells] of each cell to the nearest wall cell.
cv::Mat1f distanceToWalls(const cv::Mat1b& occupied)
{
	cv::Mat1b free = occupied == 0;
	cv::Mat1f dist;
	cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
	return dist;
}
}  // namespace

TWorldRaster rasterizeWorld(
    const TWorld& world, double resolution, double margin)
{
	if (!(resolution > 0) || !(margin >= 0))
		throw std::invalid_argument(
		    "rasterizeWorld: resolution must be > 0 and margin >= 0");
	TPoint2D lo(0, 0), hi(0, 0);
	bool first = true;
	for (const auto& w : world.walls)
		for (const auto& p : {w.a, w.b})
		{
			if (first)
				lo = hi = p;
			first = false;
			lo.x = std::min(lo.x, p.x);
			lo.y = std::min(lo.y, p.y);
			hi.x = std::max(hi.x, p.x);
			hi.y = std::max(hi.y, p.y);
		}
	TWorldRaster r;
	r.resolution = resolution;
	r.origin = {lo.x - margin, lo.y - margin};
	const double cols = std::ceil((hi.x - lo.x + 2 * margin) / resolution) + 1;
	const double rows = std::ceil((hi.y - lo.y + 2 * margin) / resolution) + 1;
	if (!(cols * rows <= 1e8))
		throw std::invalid_argument(
		    "rasterizeWorld: the world is too large for this resolution");
	r.occupied =
	    cv::Mat1b::zeros(static_cast<int>(rows), static_cast<int>(cols));
	for (const auto& w : world.walls)
		markSupercover(
		    r.occupied, (w.a.x - r.origin.x) / resolution,
		    (w.a.y - r.origin.y) / resolution,
		    (w.b.x - r.origin.x) / resolution,
		    (w.b.y - r.origin.y) / resolution);
	return r;
}

cv::Mat1b reachableFree(
    const TWorldRaster& raster, const TPoint2D& seed, double robot_radius,
    cv::Mat1b* centresOut)
{
	const cv::Mat1b free = raster.occupied == 0;
	cv::Mat1b out = cv::Mat1b::zeros(raster.occupied.size());
	if (centresOut)
		*centresOut = out.clone();
	if (raster.occupied.empty())
		return out;
	const double rCells = std::max(0.0, robot_radius) / raster.resolution;
	const cv::Mat1f dist = distanceToWalls(raster.occupied);
	cv::Mat1b centres = (dist >= static_cast<float>(rCells)) & free;

	// The seed's cell, or the nearest centre cell to it: within the seed's
	// free region when the seed is in free space (not across a wall).
	cv::Point s = raster.cellOf(seed);
	if (!raster.contains(s.x, s.y) || !centres(s.y, s.x))
	{
		cv::Mat1b region;
		if (raster.contains(s.x, s.y) && free(s.y, s.x))
		{
			region = free.clone();
			cv::floodFill(region, s, cv::Scalar(128), nullptr, 0, 0, 4);
			region = region == 128;
		}
		double best = std::numeric_limits<double>::infinity();
		cv::Point bestCell(-1, -1);
		for (int r = 0; r < centres.rows; r++)
			for (int c = 0; c < centres.cols; c++)
				if (centres(r, c) && (region.empty() || region(r, c)))
				{
					const double d = std::hypot(c - s.x, r - s.y);
					if (d < best)
					{
						best = d;
						bestCell = {c, r};
					}
				}
		if (bestCell.x < 0)
			return out;
		s = bestCell;
	}
	cv::floodFill(centres, s, cv::Scalar(128), nullptr, 0, 0, 8);
	const cv::Mat1b reached = centres == 128;
	if (centresOut)
		*centresOut = reached.clone();

	// Swept area: a disc of the robot's radius around each reached centre.
	const int k = static_cast<int>(std::floor(rCells));
	cv::Mat1b disc(2 * k + 1, 2 * k + 1, uchar(0));
	for (int i = -k; i <= k; i++)
		for (int j = -k; j <= k; j++)
			if (i * i + j * j <= rCells * rCells + 1e-9)
				disc(i + k, j + k) = 1;
	cv::dilate(reached, out, disc);
	return out & free;
}

TPoint2D defaultFreePoint(const TWorld& world)
{
	if (world.free_point)
		return *world.free_point;
	if (world.walls.empty())
		throw std::runtime_error(
		    "world '" + world.name + "' has no walls: no free point");
	const TWorldRaster r = rasterizeWorld(world, 0.05, 1.0);
	const cv::Mat1b free = r.occupied == 0;
	const cv::Mat1f dist = distanceToWalls(r.occupied);
	cv::Mat labels, stats, centroids;
	const int n =
	    cv::connectedComponentsWithStats(free, labels, stats, centroids, 4);

	// Regions touching the raster border are outside the walls.
	std::vector<bool> outside(n, false);
	outside[0] = true;  // walls
	for (int c = 0; c < r.cols(); c++)
	{
		outside[labels.at<int>(0, c)] = true;
		outside[labels.at<int>(r.rows() - 1, c)] = true;
	}
	for (int row = 0; row < r.rows(); row++)
	{
		outside[labels.at<int>(row, 0)] = true;
		outside[labels.at<int>(row, r.cols() - 1)] = true;
	}
	int region = -1;
	for (int l = 1; l < n; l++)
		if (!outside[l] &&
		    (region < 0 || stats.at<int>(l, cv::CC_STAT_AREA) >
		                       stats.at<int>(region, cv::CC_STAT_AREA)))
			region = l;

	// Without an enclosed region: the bounding box of the walls (the raster
	// minus its margin).
	const int m = static_cast<int>(std::round(1.0 / r.resolution));
	float best = -1;
	double bestOff = 0;  // ties: nearest to the raster centre (reproducible)
	cv::Point bestCell(0, 0);
	for (int row = 0; row < r.rows(); row++)
		for (int c = 0; c < r.cols(); c++)
		{
			if (!free(row, c))
				continue;
			if (region >= 0 ? labels.at<int>(row, c) != region
			                : (row < m || c < m || row >= r.rows() - m ||
			                   c >= r.cols() - m))
				continue;
			const double off =
			    std::hypot(c - 0.5 * r.cols(), row - 0.5 * r.rows());
			if (dist(row, c) > best || (dist(row, c) == best && off < bestOff))
			{
				best = dist(row, c);
				bestOff = off;
				bestCell = {c, row};
			}
		}
	return r.cellCentre(bestCell.x, bestCell.y);
}

}  // namespace gvgmap::sim
