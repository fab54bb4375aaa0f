#include <gvgmap/gvg/frontiers.h>
#include <mrpt/config/CConfigFileBase.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;

void TFrontierOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(enabled, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(min_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(clearance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(goal_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_travel_time, double, c, s);
	MRPT_LOAD_CONFIG_VAR(forget_radius, double, c, s);
	ASSERT_GT_(clearance, 0.0);
	ASSERT_GT_(goal_distance, 0.0);
	ASSERT_GT_(max_travel_time, 0.0);
}

void TFrontierOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    enabled, "drive to unseen space when no exit is left");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_length, "[m] shorter frontier stretches are ignored");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    clearance, "[m] path cells this far from anything not seen free");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    goal_distance, "[m] the goal is a path cell this near the frontier");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_travel_time, "[s] a frontier not reached in this time is dropped");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    forget_radius, "[m] no frontier this near a dropped or visited one");
}

namespace
{
bool unknown(float p)
{
	return std::abs(p - 0.5f) < 1e-3f;
}
// [m] clearance of the sight line from the goal to its frontier: a gap
// narrower than twice this is no way on (0.7 m doors pass).
constexpr double kSightClearance = 0.2;
constexpr double kTargetReach = 0.3;  // [m] pathTo(): goal cells this near

struct TCells
{
	int ox = 0, oy = 0;  //!< grid cell of (0, 0)
	int W = 0, H = 0;
	cv::Mat1b free, frontier;
};

/** Free and frontier cells of the grid cells [x0, x1] x [y0, y1] grown by
 * two cells (the rules need the neighbours' neighbours), clipped to the
 * grid. */
TCells classify(
    const COpenSpaceMapper& seen, double freeProbability, int x0, int y0,
    int x1, int y1)
{
	const auto& g = seen.grid();
	TCells c;
	c.ox = std::max(0, x0 - 2);
	c.oy = std::max(0, y0 - 2);
	c.W = std::min(static_cast<int>(g.getSizeX()) - 1, x1 + 2) - c.ox + 1;
	c.H = std::min(static_cast<int>(g.getSizeY()) - 1, y1 + 2) - c.oy + 1;
	if (c.W <= 0 || c.H <= 0)
	{
		c.W = c.H = 0;
		return c;
	}
	// getCell() is the probability of being free (MRPT's convention).
	const float freeAbove = static_cast<float>(1.0 - freeProbability);
	c.free = cv::Mat1b::zeros(c.H, c.W);
	c.frontier = cv::Mat1b::zeros(c.H, c.W);
	cv::Mat1b wall = cv::Mat1b::zeros(c.H, c.W);
	const double res = g.getResolution();
	const auto cell = [&](int x, int y)
	{ return g.getCell(x + c.ox, y + c.oy); };
	// A cell with a return is not free, whatever the rays through it say
	// (table legs, thin walls seen edge-on).
	for (int y = 0; y < c.H; y++)
		for (int x = 0; x < c.W; x++)
		{
			if (seen.isWall(
			        g.getXMin() + (x + c.ox + 0.5) * res,
			        g.getYMin() + (y + c.oy + 0.5) * res))
				wall(y, x) = 255;
			else if (cell(x, y) > freeAbove)
				c.free(y, x) = 255;
		}
	// Walls seen at grazing angles have holes of a cell or two: the space
	// behind them is no frontier. Cells next to a wall return are neither
	// frontier nor unknown-beside-a-frontier.
	cv::Mat1b nearWall;
	cv::dilate(wall, nearWall, cv::Mat1b::ones(3, 3));
	const auto open = [&](int x, int y)
	{ return unknown(cell(x, y)) && !nearWall(y, x); };
	for (int y = 1; y + 1 < c.H; y++)
		for (int x = 1; x + 1 < c.W; x++)
			if (c.free(y, x) && !nearWall(y, x) &&
			    (open(x + 1, y) || open(x - 1, y) || open(x, y + 1) ||
			     open(x, y - 1)))
				c.frontier(y, x) = 255;
	return c;
}

// Whether a kept frontier cell within `r` cells of (x, y) is in sight over
// free cells wide enough for the robot (`wide` cells from anything not
// free, except on the last `wide` + 1 cells before the frontier, which
// borders the unknown): not one seen through a gap it cannot pass.
bool seesFrontier(
    const cv::Mat1b& kept, const cv::Mat1f& toNotFree, int x, int y, float r,
    float wide)
{
	const int R = static_cast<int>(std::ceil(r));
	for (int fy = std::max(0, y - R); fy <= std::min(kept.rows - 1, y + R);
	     fy++)
		for (int fx = std::max(0, x - R); fx <= std::min(kept.cols - 1, x + R);
		     fx++)
		{
			const float d = std::hypot(fx - x, fy - y);
			if (!kept(fy, fx) || d > r)
				continue;
			cv::LineIterator it(kept, cv::Point(x, y), cv::Point(fx, fy), 8);
			bool clear = true;
			for (int k = 0; k < it.count && clear; k++, ++it)
			{
				const cv::Point q = it.pos();
				const bool last = std::hypot(fx - q.x, fy - q.y) <= wide + 1;
				clear = toNotFree(q.y, q.x) >= (last ? 1.f : wide);
			}
			if (clear)
				return true;
		}
	return false;
}
}  // namespace

bool isFrontierNear(
    const COpenSpaceMapper& seen, const TPoint2D& p, double radius,
    double freeProbability)
{
	const auto& g = seen.grid();
	const int cx = g.x2idx(static_cast<float>(p.x));
	const int cy = g.y2idx(static_cast<float>(p.y));
	const int r = static_cast<int>(std::ceil(radius / g.getResolution()));
	const TCells c =
	    classify(seen, freeProbability, cx - r, cy - r, cx + r, cy + r);
	for (int y = 0; y < c.H; y++)
		for (int x = 0; x < c.W; x++)
			if (c.frontier(y, x) && std::abs(x + c.ox - cx) <= r &&
			    std::abs(y + c.oy - cy) <= r)
				return true;
	return false;
}

namespace
{
// The nearest frontier (no target) or the path to a target point.
std::optional<TFrontierPath> planPath(
    const COpenSpaceMapper& seen, const TPoint2D& robot,
    const TFrontierOptions& o, double freeProbability,
    const std::vector<TPoint2D>& forget, const std::optional<TPoint2D>& target,
    const TLeaveRule& leave)
{
	const auto& g = seen.grid();
	const double res = g.getResolution();
	TCells c = classify(
	    seen, freeProbability, 0, 0, static_cast<int>(g.getSizeX()) - 1,
	    static_cast<int>(g.getSizeY()) - 1);
	if (c.W < 3 || c.H < 3)
		return std::nullopt;
	const auto centre = [&](int x, int y)
	{
		return TPoint2D(
		    g.getXMin() + (x + 0.5) * res, g.getYMin() + (y + 0.5) * res);
	};

	// Frontier stretches long enough, away from the forgotten ones.
	cv::Mat1i labels;
	cv::Mat stats, centroids;
	const int n = cv::connectedComponentsWithStats(
	    c.frontier, labels, stats, centroids, 8, CV_32S);
	std::vector<bool> keep(n, false);
	for (int l = 1; l < n; l++)
	{
		const int w = stats.at<int>(l, cv::CC_STAT_WIDTH);
		const int h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
		keep[l] = std::hypot(w, h) * res >= o.min_length;
	}
	cv::Mat1b kept = cv::Mat1b::zeros(c.H, c.W);
	bool any = false;
	for (int y = 0; y < c.H && !target; y++)
		for (int x = 0; x < c.W; x++)
			if (keep[labels(y, x)])
			{
				const TPoint2D p = centre(x, y);
				bool forgotten = false;
				for (const auto& f : forget)
					forgotten |= (p - f).norm() < o.forget_radius;
				if (!forgotten)
				{
					kept(y, x) = 255;
					any = true;
				}
			}
	if (!any && !target)
		return std::nullopt;

	// Cells the robot may drive through, and the goals near the frontier.
	cv::Mat1f toNotFree, toFrontier;
	cv::distanceTransform(
	    c.free, toNotFree, cv::DIST_L2, cv::DIST_MASK_PRECISE);
	cv::distanceTransform(
	    ~kept, toFrontier, cv::DIST_L2, cv::DIST_MASK_PRECISE);
	const float clear = static_cast<float>(o.clearance / res);
	const float near = static_cast<float>(o.goal_distance / res);
	const float wide = static_cast<float>(kSightClearance / res);
	const auto safe = [&](int x, int y) { return toNotFree(y, x) >= clear; };

	// Start: the robot's cell; cells near it may be less clear (see
	// TLeaveRule).
	const int sx = g.x2idx(static_cast<float>(robot.x));
	const int sy = g.y2idx(static_cast<float>(robot.y));
	if (sx < 0 || sy < 0 || sx >= c.W || sy >= c.H)
		return std::nullopt;
	const float startRadius = static_cast<float>(leave.radius / res);
	const float leaveClear =
	    std::max(1.f, static_cast<float>(leave.clearance) * clear);
	cv::Mat1b driven;
	if (leave.driven)
	{
		driven = cv::Mat1b::zeros(c.H, c.W);
		for (const auto& p : *leave.driven)
		{
			const int x = g.x2idx(static_cast<float>(p.x)) - c.ox;
			const int y = g.y2idx(static_cast<float>(p.y)) - c.oy;
			if (x >= 0 && y >= 0 && x < c.W && y < c.H)
				driven(y, x) = 255;
		}
	}
	const auto passable = [&](int x, int y)
	{
		return safe(x, y) ||
		       (toNotFree(y, x) >= leaveClear &&
		        std::hypot(x - sx, y - sy) <= startRadius) ||
		       (!driven.empty() && driven(y, x));
	};

	// Dijkstra over passable cells (8-connected) to the nearest goal.
	const int N = c.W * c.H;
	std::vector<float> cost(N, std::numeric_limits<float>::infinity());
	std::vector<int> parent(N, -1);
	using TItem = std::pair<float, int>;
	std::priority_queue<TItem, std::vector<TItem>, std::greater<>> open;
	cost[sy * c.W + sx] = 0;
	open.push({0.f, sy * c.W + sx});
	int goal = -1;
	const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
	const int dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
	const float step[8] = {1,           1,           1,           1,
	                       1.41421356f, 1.41421356f, 1.41421356f, 1.41421356f};
	while (!open.empty())
	{
		const auto [d, i] = open.top();
		open.pop();
		if (d > cost[i])
			continue;
		const int x = i % c.W, y = i / c.W;
		if (target ? (centre(x, y) - *target).norm() <= kTargetReach
		           : toFrontier(y, x) <= near &&
		                 seesFrontier(kept, toNotFree, x, y, near, wide))
		{
			goal = i;
			break;
		}
		for (int k = 0; k < 8; k++)
		{
			const int nx = x + dx[k], ny = y + dy[k];
			if (nx < 0 || ny < 0 || nx >= c.W || ny >= c.H || !passable(nx, ny))
				continue;
			const int j = ny * c.W + nx;
			// Up to 4x the length where the clearance is barely met.
			const float wall =
			    std::max(0.f, 2 * clear - toNotFree(ny, nx)) / clear;
			const float dj = d + step[k] * (1 + 3 * wall);
			if (dj < cost[j])
			{
				cost[j] = dj;
				parent[j] = i;
				open.push({cost[j], j});
			}
		}
	}
	if (goal < 0)
		return std::nullopt;

	TFrontierPath out;
	out.length = 0;
	std::vector<TPoint2D> cells;
	for (int i = goal; i >= 0; i = parent[i])
		cells.push_back(centre(i % c.W, i / c.W));
	std::reverse(cells.begin(), cells.end());
	for (const auto& p : cells)
		if (out.path.empty() || (p - out.path.back()).norm() >= 0.2)
			out.path.push_back(p);
	if ((cells.back() - out.path.back()).norm() > 1e-9)
		out.path.push_back(cells.back());
	for (size_t i = 1; i < cells.size(); i++)
		out.length += (cells[i] - cells[i - 1]).norm();
	if (target)
	{
		out.frontier = *target;
		return out;
	}
	// The frontier cell nearest the goal.
	const int gx = goal % c.W, gy = goal / c.W;
	const int r = static_cast<int>(std::ceil(near)) + 1;
	double best = std::numeric_limits<double>::infinity();
	out.frontier = cells.back();
	for (int y = std::max(0, gy - r); y <= std::min(c.H - 1, gy + r); y++)
		for (int x = std::max(0, gx - r); x <= std::min(c.W - 1, gx + r); x++)
			if (kept(y, x) && std::hypot(x - gx, y - gy) < best)
			{
				best = std::hypot(x - gx, y - gy);
				out.frontier = centre(x, y);
			}
	return out;
}

}  // namespace

std::optional<TFrontierPath> nearestFrontier(
    const COpenSpaceMapper& seen, const TPoint2D& robot,
    const TFrontierOptions& o, double freeProbability,
    const std::vector<TPoint2D>& forget, const TLeaveRule& leave)
{
	return planPath(
	    seen, robot, o, freeProbability, forget, std::nullopt, leave);
}

std::optional<TFrontierPath> pathTo(
    const COpenSpaceMapper& seen, const TPoint2D& robot, const TPoint2D& target,
    const TFrontierOptions& o, double freeProbability, const TLeaveRule& leave)
{
	return planPath(seen, robot, o, freeProbability, {}, target, leave);
}

}  // namespace gvgmap::gvg
