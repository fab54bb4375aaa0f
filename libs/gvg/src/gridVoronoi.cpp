#include <gvgmap/gvg/gridVoronoi.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace gvgmap::gvg
{
void TGridSkeletonOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(min_clearance_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_length_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_subtract_clearance_drop, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(junction_merge_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(junction_refine_radius_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(resolution_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(local_grid_cells, int, c, s);
	MRPT_LOAD_CONFIG_VAR(local_obstacle_dilate_px, int, c, s);
	ASSERTMSG_(
	    min_clearance_m >= 0 && spur_length_m >= 0 && junction_merge_m >= 0,
	    mrpt::format(
	        "[%s] min_clearance_m, spur_length_m and junction_merge_m must be "
	        ">= 0",
	        s.c_str()));
	ASSERTMSG_(
	    resolution_m > 0,
	    mrpt::format("[%s] resolution_m must be > 0", s.c_str()));
	ASSERTMSG_(
	    local_grid_cells >= 8 && local_obstacle_dilate_px >= 0,
	    mrpt::format(
	        "[%s] local_grid_cells must be >= 8 and local_obstacle_dilate_px "
	        ">= 0",
	        s.c_str()));
}

void TGridSkeletonOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_clearance_m, "Drop skeleton pixels nearer to obstacles [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_length_m, "Prune leaf branches shorter than this [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_subtract_clearance_drop,
	    "Spur length minus the clearance lost from junction to leaf");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    junction_merge_m, "Merge junction pixels nearer than this [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    junction_refine_radius_m,
	    "0: junction at the centroid; >0: max clearance within it [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(resolution_m, "Local grid cell size [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(local_grid_cells, "Local grid side [cells]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    local_obstacle_dilate_px, "Dilation of the scan points [cells]");
}

mrpt::math::TPoint2D gridCellCentre(
    int col, int row, int rows, double resolution,
    const mrpt::math::TPoint2D& origin)
{
	return {
	    origin.x + (col + 0.5) * resolution,
	    origin.y + (rows - 1 - row + 0.5) * resolution};
}

bool gridCellOf(
    const mrpt::math::TPoint2D& p, int rows, int cols, double resolution,
    const mrpt::math::TPoint2D& origin, int& col, int& row)
{
	const double fc = std::floor((p.x - origin.x) / resolution);
	const double fy = std::floor((p.y - origin.y) / resolution);
	if (fc < 0 || fc >= cols || fy < 0 || fy >= rows)
		return false;
	col = static_cast<int>(fc);
	row = rows - 1 - static_cast<int>(fy);
	return true;
}

std::vector<mrpt::math::TPoint2D> positionsOf(
    const std::vector<TGridJunction>& junctions)
{
	std::vector<mrpt::math::TPoint2D> out;
	out.reserve(junctions.size());
	for (const auto& j : junctions)
		out.push_back(j.pos);
	return out;
}

namespace
{
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0)
{
	return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Neighbour k, clockwise from north, is bit k of an 8-neighbour code.
constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};

/** Lookup tables indexed by the 8-neighbour code of a pixel. */
struct TLuts
{
	uint8_t zhangSuen[2][256];  //!< deletable in sub-iteration 0 / 1
	uint8_t transitions[256];   //!< 0->1 transitions around the ring
	uint8_t count[256];         //!< foreground neighbours
	uint8_t simple[256];        //!< removable without changing 8-connectivity
	/** Corner of a 2x2 block of foreground pixels: where two diagonal
	 * lines cross, the thinned skeleton keeps such a block (no pixel of it
	 * is simple), and each of its pixels has only two transitions. */
	uint8_t inBlock[256];

	TLuts()
	{
		for (int code = 0; code < 256; code++)
		{
			auto bit = [code](int k) { return (code >> (k & 7)) & 1; };
			int t = 0, n = 0;
			for (int k = 0; k < 8; k++)
			{
				n += bit(k);
				if (!bit(k) && bit(k + 1))
					t++;
			}
			transitions[code] = static_cast<uint8_t>(t);
			count[code] = static_cast<uint8_t>(n);
			inBlock[code] =
			    (bit(0) && bit(1) && bit(2)) || (bit(2) && bit(3) && bit(4)) ||
			    (bit(4) && bit(5) && bit(6)) || (bit(6) && bit(7) && bit(0));
			const int N = bit(0), E = bit(2), S = bit(4), W = bit(6);
			const bool common = n >= 2 && n <= 6 && t == 1;
			zhangSuen[0][code] = common && !(N && E && S) && !(E && S && W);
			zhangSuen[1][code] = common && !(N && E && W) && !(N && S && W);

			// 8-connected components of the foreground neighbours: ring
			// neighbours are 4-adjacent, and two edge neighbours (N, E, S,
			// W) two steps apart are diagonal neighbours of each other.
			int parent[8];
			std::iota(parent, parent + 8, 0);
			auto find = [&parent](int a)
			{
				while (parent[a] != a)
					a = parent[a] = parent[parent[a]];
				return a;
			};
			for (int k = 0; k < 8; k++)
			{
				if (!bit(k))
					continue;
				if (bit(k + 1))
					parent[find(k)] = find((k + 1) & 7);
				if (k % 2 == 0 && bit(k + 2))
					parent[find(k)] = find((k + 2) & 7);
			}
			int comps = 0;
			for (int k = 0; k < 8; k++)
				if (bit(k) && find(k) == k)
					comps++;
			const bool border = !N || !E || !S || !W;
			simple[code] = n >= 2 && comps == 1 && border;
		}
	}
};

const TLuts& luts()
{
	static const TLuts l;
	return l;
}

/** A binary image with a one pixel background border, addressed by a
 * linear index so that the 8 neighbours are constant offsets. */
struct TPadded
{
	int rows = 0, cols = 0, stride = 0;
	std::vector<uint8_t> v;
	std::array<int, 8> off{};

	explicit TPadded(const cv::Mat1b& m)
	    : rows(m.rows), cols(m.cols), stride(m.cols + 2)
	{
		v.assign(static_cast<size_t>(rows + 2) * stride, 0);
		for (int r = 0; r < rows; r++)
		{
			const uint8_t* src = m.ptr<uint8_t>(r);
			uint8_t* dst = &v[index(r, 0)];
			for (int c = 0; c < cols; c++)
				dst[c] = src[c] ? 1 : 0;
		}
		for (int k = 0; k < 8; k++)
			off[k] = kDy[k] * stride + kDx[k];
	}
	int index(int r, int c) const { return (r + 1) * stride + c + 1; }
	int row(int i) const { return i / stride - 1; }
	int col(int i) const { return i % stride - 1; }
	uint8_t code(int i) const
	{
		uint8_t c = 0;
		for (int k = 0; k < 8; k++)
			if (v[i + off[k]])
				c |= static_cast<uint8_t>(1u << k);
		return c;
	}
	std::vector<int> foreground() const
	{
		std::vector<int> out;
		for (int r = 0; r < rows; r++)
			for (int i = index(r, 0), e = i + cols; i < e; i++)
				if (v[i])
					out.push_back(i);
		return out;
	}
	cv::Mat1b toMat() const
	{
		cv::Mat1b m(rows, cols);
		for (int r = 0; r < rows; r++)
		{
			const uint8_t* src = &v[index(r, 0)];
			uint8_t* dst = m.ptr<uint8_t>(r);
			for (int c = 0; c < cols; c++)
				dst[c] = src[c] ? 255 : 0;
		}
		return m;
	}
};

/** Zhang-Suen thinning; every pixel is examined again by a sub-iteration
 * only if a neighbour was deleted since it was last examined by it. */
void zhangSuen(TPadded& g)
{
	const TLuts& L = luts();
	std::vector<int> queue[2];
	std::vector<uint8_t> queued(g.v.size(), 0);
	for (int r = 0; r < g.rows; r++)
		for (int i = g.index(r, 0), e = i + g.cols; i < e; i++)
			if (g.v[i] && g.code(i) != 0xFF)
			{
				queue[0].push_back(i);
				queue[1].push_back(i);
				queued[i] = 3;
			}
	std::vector<int> del;
	for (int p = 0; !queue[0].empty() || !queue[1].empty(); p ^= 1)
	{
		auto& q = queue[p];
		const uint8_t bitP = static_cast<uint8_t>(1u << p);
		del.clear();
		for (int i : q)
		{
			queued[i] &= static_cast<uint8_t>(~bitP);
			if (g.v[i] && L.zhangSuen[p][g.code(i)])
				del.push_back(i);
		}
		q.clear();
		for (int i : del)
			g.v[i] = 0;
		for (int i : del)
			for (int k = 0; k < 8; k++)
			{
				const int j = i + g.off[k];
				if (!g.v[j])
					continue;
				for (int pp = 0; pp < 2; pp++)
					if (!(queued[j] & (1u << pp)))
					{
						queued[j] |= static_cast<uint8_t>(1u << pp);
						queue[pp].push_back(j);
					}
			}
	}
}

/** Sequentially removes 8-simple non-end pixels: the skeleton becomes one
 * pixel thin in the 8-connected sense (no staircases, no 2x2 blocks). */
void removeSimplePixels(TPadded& g, std::vector<int>& pixels)
{
	const TLuts& L = luts();
	for (int pass = 0; pass < 4; pass++)
	{
		bool changed = false;
		for (int i : pixels)
			if (g.v[i] && L.simple[g.code(i)])
			{
				g.v[i] = 0;
				changed = true;
			}
		if (!changed)
			break;
	}
	pixels.erase(
	    std::remove_if(
	        pixels.begin(), pixels.end(), [&g](int i) { return !g.v[i]; }),
	    pixels.end());
}

struct TSpur
{
	std::vector<int> pixels;  //!< leaf first, junction excluded
	int junction = -1;        //!< -1: the branch ends in another leaf
	double effectiveLength = 0;
};

class Pruner
{
public:
	Pruner(
	    TPadded& g, const cv::Mat1f& dist, double res,
	    const TGridSkeletonOptions& o)
	    : g_(g), dist_(dist), res_(res), o_(o), stamp_(g.v.size(), 0)
	{
		double maxClr = 0;
		cv::minMaxLoc(dist, nullptr, &maxClr);
		walkLimit_ = o.spur_length_m + maxClr + 2 * res;
	}

	void run(std::vector<int>& pixels)
	{
		const TLuts& L = luts();
		std::vector<TSpur> spurs;
		for (int pass = 0; pass < 1000; pass++)
		{
			spurs.clear();
			bool changed = false;
			for (int i : pixels)
			{
				if (!g_.v[i])
					continue;
				const uint8_t code = g_.code(i);
				if (L.count[code] == 0)
				{
					g_.v[i] = 0;
					changed = true;
					continue;
				}
				if (L.transitions[code] > 1)
					continue;
				if (clearance(i) > o_.spur_length_m)
					continue;
				TSpur s;
				if (walk(i, s))
					spurs.push_back(std::move(s));
			}
			protectLastBranches(spurs);
			for (const auto& s : spurs)
				for (int i : s.pixels)
				{
					changed = changed || g_.v[i];
					g_.v[i] = 0;
				}
			pixels.erase(
			    std::remove_if(
			        pixels.begin(), pixels.end(),
			        [this](int i) { return !g_.v[i]; }),
			    pixels.end());
			if (!changed)
				break;
		}
	}

private:
	TPadded& g_;
	const cv::Mat1f& dist_;
	double res_;
	const TGridSkeletonOptions& o_;
	std::vector<uint32_t> stamp_;
	uint32_t walkId_ = 0;
	double walkLimit_ = 0;

	double clearance(int i) const { return dist_(g_.row(i), g_.col(i)); }

	/** Follows the branch from `leaf`; true if it must be pruned. */
	bool walk(int leaf, TSpur& s)
	{
		const TLuts& L = luts();
		walkId_++;
		stamp_[leaf] = walkId_;
		s.pixels.assign(1, leaf);
		double len = 0;
		int cur = leaf;
		for (;;)
		{
			int next4 = -1, next8 = -1;
			for (int k = 0; k < 8; k++)
			{
				const int j = cur + g_.off[k];
				if (!g_.v[j] || stamp_[j] == walkId_)
					continue;
				if (L.transitions[g_.code(j)] >= 3)
				{
					s.junction = j;
					len += (k % 2 ? M_SQRT2 : 1.0) * res_;
					break;
				}
				if (k % 2 == 0 && next4 < 0)
					next4 = j;
				if (k % 2 == 1 && next8 < 0)
					next8 = j;
			}
			if (s.junction >= 0)
				break;
			const int next = next4 >= 0 ? next4 : next8;
			if (next < 0)
				break;  // another leaf: an isolated piece
			len += (next4 >= 0 ? 1.0 : M_SQRT2) * res_;
			if (len > walkLimit_)
				return false;
			stamp_[next] = walkId_;
			s.pixels.push_back(next);
			cur = next;
		}
		const double cLeaf = clearance(leaf);
		if (s.junction < 0)
		{
			s.effectiveLength = len;
			return len < o_.spur_length_m &&
			       clearance(s.pixels.back()) <= o_.spur_length_m;
		}
		double drop = 0;
		if (o_.spur_subtract_clearance_drop)
			drop = std::max(0.0, clearance(s.junction) - cLeaf);
		s.effectiveLength = len - drop;
		return s.effectiveLength < o_.spur_length_m;
	}

	/** A junction keeps its longest branch when all of them are spurs. */
	void protectLastBranches(std::vector<TSpur>& spurs)
	{
		const TLuts& L = luts();
		std::vector<size_t> order(spurs.size());
		std::iota(order.begin(), order.end(), 0);
		std::sort(
		    order.begin(), order.end(),
		    [&spurs](size_t a, size_t b)
		    {
			    if (spurs[a].junction != spurs[b].junction)
				    return spurs[a].junction < spurs[b].junction;
			    return spurs[a].effectiveLength > spurs[b].effectiveLength;
		    });
		std::vector<bool> keep(spurs.size(), false);
		for (size_t a = 0; a < order.size();)
		{
			size_t b = a;
			const int j = spurs[order[a]].junction;
			while (b < order.size() && spurs[order[b]].junction == j)
				b++;
			if (j >= 0 && b - a >= L.transitions[g_.code(j)])
				keep[order[a]] = true;
			a = b;
		}
		size_t n = 0;
		for (size_t i = 0; i < spurs.size(); i++)
		{
			if (keep[i])
				continue;
			if (n != i)
				spurs[n] = std::move(spurs[i]);
			n++;
		}
		spurs.resize(n);
	}
};

/** Junction clusters, their degrees and the leaves of the skeleton. */
void findJunctions(
    const TPadded& g, const std::vector<int>& pixels,
    const TGridSkeletonOptions& o, TGridSkeleton& out)
{
	const TLuts& L = luts();
	const double res = out.resolution;
	std::vector<int> junc;
	for (int i : pixels)
	{
		const uint8_t code = g.code(i);
		// A 2x2 block is a junction candidate too: the branches leaving
		// its cluster decide (degree >= 3 below).
		if (L.transitions[code] >= 3 || L.inBlock[code])
			junc.push_back(i);
		else if (L.transitions[code] <= 1)
		{
			TGridJunction e;
			e.pos = gridCellCentre(g.col(i), g.row(i), g.rows, res, out.origin);
			e.clearance_m = out.distance_m(g.row(i), g.col(i));
			e.degree = 1;
			out.endpoints.push_back(e);
		}
	}

	// Single-linkage clusters (junc is in raster order: sorted by row).
	const double mergePx = o.junction_merge_m / res;
	std::vector<int> parent(junc.size());
	std::iota(parent.begin(), parent.end(), 0);
	auto find = [&parent](int a)
	{
		while (parent[a] != a)
			a = parent[a] = parent[parent[a]];
		return a;
	};
	for (size_t a = 0; a < junc.size(); a++)
		for (size_t b = a + 1; b < junc.size(); b++)
		{
			const int dr = g.row(junc[b]) - g.row(junc[a]);
			if (dr >= mergePx && dr > 1)
				break;
			const int dc = g.col(junc[b]) - g.col(junc[a]);
			const bool adjacent = dr <= 1 && std::abs(dc) <= 1;
			if (adjacent || dr * dr + dc * dc < mergePx * mergePx)
				parent[find(static_cast<int>(a))] = find(static_cast<int>(b));
		}
	std::vector<int> clusterOfJunc(junc.size(), -1);
	int nClusters = 0;
	for (size_t a = 0; a < junc.size(); a++)
	{
		const int root = find(static_cast<int>(a));
		if (clusterOfJunc[root] < 0)
			clusterOfJunc[root] = nClusters++;
		clusterOfJunc[a] = clusterOfJunc[root];
	}
	std::vector<int> cluster(g.v.size(), -1);  // per pixel, junctions only
	std::vector<std::vector<int>> members(nClusters);
	for (size_t a = 0; a < junc.size(); a++)
	{
		cluster[junc[a]] = clusterOfJunc[a];
		members[clusterOfJunc[a]].push_back(junc[a]);
	}

	// Chains: 8-connected components of the non-junction pixels, where two
	// pixels next to a same junction pixel are not linked (the arms of a +
	// touch each other diagonally around its centre).
	auto shareJunction = [&](int a, int b)
	{
		for (int k = 0; k < 8; k++)
		{
			const int j = a + g.off[k];
			if (cluster[j] < 0)
				continue;
			if (std::abs(g.row(j) - g.row(b)) <= 1 &&
			    std::abs(g.col(j) - g.col(b)) <= 1)
				return true;
		}
		return false;
	};
	std::vector<int> degree(nClusters, 0);
	std::vector<uint8_t> seen(g.v.size(), 0);
	std::vector<int> chain, touched;
	const double merge2 = mergePx * mergePx;
	for (int start : pixels)
	{
		if (seen[start] || cluster[start] >= 0)
			continue;
		chain.assign(1, start);
		seen[start] = 1;
		touched.clear();
		bool hasLeaf = false;
		for (size_t h = 0; h < chain.size(); h++)
		{
			const int i = chain[h];
			if (L.transitions[g.code(i)] <= 1)
				hasLeaf = true;
			for (int k = 0; k < 8; k++)
			{
				const int j = i + g.off[k];
				if (!g.v[j])
					continue;
				if (cluster[j] >= 0)
					touched.push_back(cluster[j]);
				else if (!seen[j] && !shareJunction(i, j))
				{
					seen[j] = 1;
					chain.push_back(j);
				}
			}
		}
		std::sort(touched.begin(), touched.end());
		touched.erase(
		    std::unique(touched.begin(), touched.end()), touched.end());
		if (touched.size() >= 2 || (touched.size() == 1 && hasLeaf))
		{
			for (int c : touched)
				degree[c]++;
			continue;
		}
		if (touched.empty())
			continue;
		// Both ends in the same cluster: internal unless it leaves it.
		const int c = touched[0];
		bool internal = true;
		for (size_t h = 0; h < chain.size() && internal; h++)
		{
			bool near = false;
			for (int m : members[c])
			{
				const double dr = g.row(m) - g.row(chain[h]);
				const double dc = g.col(m) - g.col(chain[h]);
				if (dr * dr + dc * dc < merge2)
				{
					near = true;
					break;
				}
			}
			internal = near;
		}
		if (!internal)
			degree[c] += 2;
	}
	// Adjacent junction pixels of different clusters (tiny merge radius).
	std::vector<std::pair<int, int>> links;
	for (int i : junc)
		for (int k = 0; k < 8; k++)
		{
			const int j = i + g.off[k];
			if (cluster[j] >= 0 && cluster[j] != cluster[i])
				links.emplace_back(
				    std::min(cluster[i], cluster[j]),
				    std::max(cluster[i], cluster[j]));
		}
	std::sort(links.begin(), links.end());
	links.erase(std::unique(links.begin(), links.end()), links.end());
	for (const auto& l : links)
	{
		degree[l.first]++;
		degree[l.second]++;
	}

	const double refinePx = o.junction_refine_radius_m / res;
	std::vector<int> region;
	std::vector<uint8_t> inRegion(refinePx > 0 ? g.v.size() : 0, 0);
	for (int c = 0; c < nClusters; c++)
	{
		if (degree[c] < 3)
			continue;
		double sr = 0, sc = 0;
		for (int m : members[c])
		{
			sr += g.row(m);
			sc += g.col(m);
		}
		const double n = static_cast<double>(members[c].size());
		double mr = sr / n, mc = sc / n;
		double clearance = out.distance_m(
		    static_cast<int>(std::lround(mr)),
		    static_cast<int>(std::lround(mc)));
		if (refinePx > 0)
		{
			// Skeleton pixels connected to the cluster within the radius:
			// the one of largest clearance (ties: nearest to the centroid).
			const double cr = mr, cc = mc;
			double bestD2 = 0;
			clearance = -1;
			region.assign(members[c].begin(), members[c].end());
			for (int i : region)
				inRegion[i] = 1;
			for (size_t h = 0; h < region.size(); h++)
			{
				const int i = region[h];
				const double dr = g.row(i) - cr, dc = g.col(i) - cc;
				const double d2 = dr * dr + dc * dc;
				const float clr = out.distance_m(g.row(i), g.col(i));
				if (clr > clearance || (clr == clearance && d2 < bestD2))
				{
					clearance = clr;
					bestD2 = d2;
					mr = g.row(i);
					mc = g.col(i);
				}
				for (int k = 0; k < 8; k++)
				{
					const int j = i + g.off[k];
					if (!g.v[j] || inRegion[j])
						continue;
					const double er = g.row(j) - cr, ec = g.col(j) - cc;
					if (er * er + ec * ec > refinePx * refinePx)
						continue;
					inRegion[j] = 1;
					region.push_back(j);
				}
			}
			for (int i : region)
				inRegion[i] = 0;
		}
		TGridJunction j;
		j.pos = {
		    out.origin.x + (mc + 0.5) * res,
		    out.origin.y + (g.rows - 1 - mr + 0.5) * res};
		j.clearance_m = clearance;
		j.degree = degree[c];
		out.junctions.push_back(j);
	}
}

}  // namespace

cv::Mat1b thinBinaryMask(const cv::Mat1b& mask)
{
	TPadded g(mask);
	zhangSuen(g);
	std::vector<int> px = g.foreground();
	removeSimplePixels(g, px);
	return g.toMat();
}

TGridSkeleton computeGridSkeleton(
    const cv::Mat1b& freeMask, double resolution,
    const mrpt::math::TPoint2D& origin, const TGridSkeletonOptions& opts)
{
	ASSERT_(resolution > 0);
	ASSERT_(!freeMask.empty());
	TGridSkeleton out;
	out.resolution = resolution;
	out.origin = origin;

	// 1. Distance transform (the image border counts as obstacle).
	auto t0 = Clock::now();
	{
		cv::Mat1b padded;
		cv::copyMakeBorder(
		    freeMask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
		cv::Mat1f d;
		cv::distanceTransform(padded, d, cv::DIST_L2, cv::DIST_MASK_PRECISE);
		out.distance_m =
		    d(cv::Rect(1, 1, freeMask.cols, freeMask.rows)) * resolution;
	}
	out.timing.distance = secondsSince(t0);

	// 2. Thinning.
	t0 = Clock::now();
	TPadded g(freeMask);
	zhangSuen(g);
	std::vector<int> pixels = g.foreground();
	removeSimplePixels(g, pixels);
	out.timing.thinning = secondsSince(t0);

	// 3. + 4. Clearance filter and spur pruning.
	t0 = Clock::now();
	for (int i : pixels)
		if (out.distance_m(g.row(i), g.col(i)) < opts.min_clearance_m)
			g.v[i] = 0;
	Pruner(g, out.distance_m, resolution, opts).run(pixels);
	out.timing.pruning = secondsSince(t0);

	// 5. Junctions and leaves.
	t0 = Clock::now();
	findJunctions(g, pixels, opts, out);
	out.skeleton = g.toMat();
	out.timing.junctions = secondsSince(t0);
	return out;
}

TGridSkeleton computeLocalGridSkeleton(
    const std::vector<mrpt::math::TPoint2D>& pts,
    const TGridSkeletonOptions& opts, const mrpt::math::TPoint2D& sensor)
{
	const auto t0 = Clock::now();
	const int n = opts.local_grid_cells;
	const double res = opts.resolution_m;
	const mrpt::math::TPoint2D origin(-0.5 * n * res, -0.5 * n * res);
	cv::Mat1b freeMask(n, n, uint8_t(0));
	cv::Mat1b obstacles(n, n, uint8_t(0));

	// Free space: the polygon of the points sorted by bearing.
	std::vector<std::pair<double, size_t>> byBearing;
	byBearing.reserve(pts.size());
	for (size_t i = 0; i < pts.size(); i++)
		byBearing.emplace_back(
		    std::atan2(pts[i].y - sensor.y, pts[i].x - sensor.x), i);
	std::sort(byBearing.begin(), byBearing.end());
	constexpr int kShift = 8;
	const double scale = 1 << kShift;
	auto toPixel = [&](const mrpt::math::TPoint2D& p)
	{
		const double u = (p.x - origin.x) / res - 0.5;
		const double v = (n - 1) - ((p.y - origin.y) / res - 0.5);
		return cv::Point(
		    static_cast<int>(std::lround(u * scale)),
		    static_cast<int>(std::lround(v * scale)));
	};
	if (byBearing.size() >= 2)
	{
		size_t gapAfter = byBearing.size() - 1;  // wrap-around gap
		double gap =
		    byBearing.front().first + 2 * M_PI - byBearing.back().first;
		for (size_t i = 0; i + 1 < byBearing.size(); i++)
		{
			const double d = byBearing[i + 1].first - byBearing[i].first;
			if (d > gap)
			{
				gap = d;
				gapAfter = i;
			}
		}
		std::vector<cv::Point> poly;
		poly.reserve(byBearing.size() + 1);
		for (size_t k = 0; k < byBearing.size(); k++)
		{
			const size_t i = (gapAfter + 1 + k) % byBearing.size();
			poly.push_back(toPixel(pts[byBearing[i].second]));
		}
		if (gap >= 0.5 * M_PI)
			poly.push_back(toPixel(sensor));
		cv::fillPoly(
		    freeMask, std::vector<std::vector<cv::Point>>{poly},
		    cv::Scalar(255), cv::LINE_8, kShift);
	}
	for (const auto& p : pts)
	{
		int c = 0, r = 0;
		if (gridCellOf(p, n, n, res, origin, c, r))
			obstacles(r, c) = 255;
	}
	if (opts.local_obstacle_dilate_px > 0)
	{
		const int k = 2 * opts.local_obstacle_dilate_px + 1;
		cv::dilate(
		    obstacles, obstacles,
		    cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
	}
	freeMask.setTo(0, obstacles);
	const double tRaster = secondsSince(t0);

	TGridSkeleton out = computeGridSkeleton(freeMask, res, origin, opts);
	out.timing.rasterise = tRaster;
	return out;
}

}  // namespace gvgmap::gvg
