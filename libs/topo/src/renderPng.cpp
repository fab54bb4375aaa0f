#include <gvgmap/topo/render.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/core/format.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace gvgmap::topo
{
using mrpt::math::TPoint2D;

namespace
{
constexpr size_t kNumTypes = 12;

// Figure 1 models, in TMeetPointType order (R, G, B).
const std::array<mrpt::img::TColor, kNumTypes> kTypeColors = {
    mrpt::img::TColor(128, 128, 128),  // unknown
    mrpt::img::TColor(188, 189, 34),   // straight
    mrpt::img::TColor(23, 190, 207),   // turn_left
    mrpt::img::TColor(0, 128, 128),    // turn_right
    mrpt::img::TColor(148, 103, 189),  // t_junction_left
    mrpt::img::TColor(227, 119, 194),  // t_junction_right
    mrpt::img::TColor(140, 86, 75),    // t_junction_end
    mrpt::img::TColor(214, 39, 40),    // crossing
    mrpt::img::TColor(255, 215, 0),    // open_space
    mrpt::img::TColor(0, 0, 128),      // dead_end
    mrpt::img::TColor(152, 223, 138),  // obstacle_avoidable
    mrpt::img::TColor(128, 0, 0)       // obstacle_blocking
};

// Layer colours (B, G, R).
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kScanColor(175, 175, 175);
const cv::Scalar kTrajColor(230, 80, 30);
const cv::Scalar kTruthColor(60, 160, 0);
const cv::Scalar kEdgeColor(0, 110, 220);
const cv::Scalar kRevisitColor(160, 0, 200);
const cv::Scalar kExploredColor(80, 80, 80);
const cv::Scalar kUnexploredColor(30, 30, 220);
const cv::Scalar kTextColor(30, 30, 30);

constexpr int kShift = 4;  // sub-pixel bits of the cv drawing calls
constexpr double kShiftScale = 1 << kShift;
constexpr int kTitleBandPx = 52;
constexpr int kLegendWidthPx = 240;
constexpr int kLegendRowPx = 18;
constexpr int kMinWidthPx = 560;
constexpr double kMinExtent = 2.0;         // [m]
constexpr double kExitBoundsMargin = 1.0;  // [m] room for exit ticks
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Point sp(const cv::Point2d& p)
{
	return {cvRound(p.x * kShiftScale), cvRound(p.y * kShiftScale)};
}

void aaLine(
    cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b,
    const cv::Scalar& c, int thickness)
{
	cv::line(img, sp(a), sp(b), c, thickness, cv::LINE_AA, kShift);
}

void aaDisc(
    cv::Mat& img, const cv::Point2d& p, double r, const cv::Scalar& c,
    int thickness = cv::FILLED)
{
	cv::circle(
	    img, sp(p), std::max(1, cvRound(r * kShiftScale)), c, thickness,
	    cv::LINE_AA, kShift);
}

/** Dashes along a polyline; the on/off pattern carries over the vertices. */
void dashedPolyline(
    cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& c,
    int thickness, double on, double off)
{
	const double period = on + off;
	double phase = 0;  // arc length within the current period
	for (size_t i = 1; i < pts.size(); i++)
	{
		const cv::Point2d a = pts[i - 1], d = pts[i] - pts[i - 1];
		const double L = std::hypot(d.x, d.y);
		if (L <= 0)
			continue;
		double s = 0;
		while (L - s > 1e-9)
		{
			if (phase < on)
			{
				const double e = std::min(L, s + (on - phase));
				aaLine(img, a + d * (s / L), a + d * (e / L), c, thickness);
				phase += e - s;
				s = e;
			}
			else
			{
				const double e = std::min(L, s + (period - phase));
				phase += e - s;
				s = e;
			}
			// Float rounding can leave phase a hair below a boundary: snap it
			// so every pass makes progress.
			if (phase >= period - 1e-9)
				phase = 0;
			else if (phase < on && on - phase < 1e-9)
				phase = on;
		}
	}
}

void dottedLine(
    cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b,
    const cv::Scalar& c, double step, double radius)
{
	const cv::Point2d d = b - a;
	const double L = std::hypot(d.x, d.y);
	for (double s = 0; s <= L + 1e-9; s += step)
		aaDisc(img, a + d * (L > 0 ? s / L : 0), radius, c);
}

/** Text over a 75 % white box, readable whatever lies below. */
void boxedText(
    cv::Mat& img, const std::string& s, cv::Point org, double fontScale,
    const cv::Scalar& c)
{
	int base = 0;
	const cv::Size ts = cv::getTextSize(s, kFont, fontScale, 1, &base);
	const cv::Rect box = cv::Rect(
	                         org.x - 2, org.y - ts.height - 2, ts.width + 4,
	                         ts.height + base + 3) &
	                     cv::Rect(0, 0, img.cols, img.rows);
	if (box.area() > 0)
	{
		cv::Mat roi = img(box);
		cv::addWeighted(
		    roi, 0.25, cv::Mat(roi.size(), roi.type(), kWhite), 0.75, 0, roi);
	}
	cv::putText(img, s, org, kFont, fontScale, c, 1, cv::LINE_AA);
}

double nodeCorePx(double scale, double clearance)
{
	return std::max(4.0, std::min(0.4 * clearance * scale, 8.0));
}

double nodeDiscPx(double scale, double clearance)
{
	return std::max(4.0, clearance * scale);
}

constexpr double kLabelFontScale = 0.42;

std::string nodeLabel(const gvg::TMeetPoint& n)
{
	return mrpt::format(
	    "N%u %s d%u", static_cast<unsigned>(n.id), laser::toString(n.type),
	    static_cast<unsigned>(n.degree));
}

int labelWidthPx(const gvg::TMeetPoint& n)
{
	int baseline = 0;
	return cv::getTextSize(nodeLabel(n), kFont, kLabelFontScale, 1, &baseline)
	    .width;
}

struct TLegendEntry
{
	enum Kind
	{
		Header,
		Type,
		Scan,
		Traj,
		Truth,
		Edge,
		Revisit,
		Explored,
		Unexplored,
		Reference,
		ReferenceEdge
	};
	Kind kind;
	std::string text;
	laser::TMeetPointType type = laser::TMeetPointType::Unknown;
};

std::vector<TLegendEntry> legendEntries(const TMapRenderData& d)
{
	std::array<size_t, kNumTypes> count{};
	for (const auto& n : d.graph.nodes)
	{
		const auto i = static_cast<size_t>(n.type);
		if (i < kNumTypes)
			count[i]++;
	}
	std::vector<TLegendEntry> v;
	v.push_back({TLegendEntry::Header, "Meet-point types"});
	for (size_t i = 0; i < kNumTypes; i++)
	{
		const auto t = static_cast<laser::TMeetPointType>(i);
		std::string s = laser::toString(t);
		if (count[i])
			s += mrpt::format(" (%zu)", count[i]);
		v.push_back({TLegendEntry::Type, s, t});
	}
	v.push_back({TLegendEntry::Header, "Layers"});
	v.push_back({TLegendEntry::Scan, "laser points"});
	v.push_back({TLegendEntry::Traj, "robot path"});
	if (!d.truthTrajectory.empty())
		v.push_back({TLegendEntry::Truth, "ground truth path"});
	v.push_back({TLegendEntry::Edge, "GVG edge"});
	v.push_back({TLegendEntry::Revisit, "revisit edge (loop)"});
	v.push_back({TLegendEntry::Explored, "explored exit"});
	v.push_back({TLegendEntry::Unexplored, "unexplored exit"});
	if (!d.referenceJunctions.empty())
		v.push_back({TLegendEntry::Reference, "reference junction"});
	if (!d.referenceEdges.empty())
		v.push_back({TLegendEntry::ReferenceEdge, "reference edge"});
	return v;
}

int legendHeightPx(const TMapRenderData& d)
{
	return 16 + kLegendRowPx * static_cast<int>(legendEntries(d).size());
}

void drawLegend(cv::Mat& img, const TMapRenderData& d, const TPngMapping& m)
{
	const auto entries = legendEntries(d);
	const int x0 = m.legendX + 8, x1 = m.width - 10;
	const int y0 = m.titleHeight + 8;
	const int y1 = std::min(m.height - 10, y0 + legendHeightPx(d));
	cv::rectangle(img, {x0, y0}, {x1, y1}, kWhite, cv::FILLED);
	cv::rectangle(img, {x0, y0}, {x1, y1}, cv::Scalar(150, 150, 150), 1);
	int y = y0 + 8 + kLegendRowPx / 2;
	const double sx = x0 + 22;  // centre of the symbol column
	for (const auto& e : entries)
	{
		if (y + kLegendRowPx / 2 > y1)
			break;
		const cv::Point2d c(sx, y);
		switch (e.kind)
		{
			case TLegendEntry::Header:
				break;
			case TLegendEntry::Type:
				aaDisc(img, c, 5.5, colorForTypeBgr(e.type));
				aaDisc(img, c, 5.5, kBlack, 1);
				break;
			case TLegendEntry::Scan:
				for (int k = -12; k <= 12; k += 2)
					img.at<cv::Vec3b>(y + (k % 4 ? 1 : -1), cvRound(sx) + k) =
					    cv::Vec3b(175, 175, 175);
				break;
			case TLegendEntry::Traj:
				aaLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0),
				    kTrajColor, 2);
				break;
			case TLegendEntry::Truth:
				aaLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0),
				    kTruthColor, 1);
				break;
			case TLegendEntry::Edge:
				aaLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0),
				    kEdgeColor, 4);
				break;
			case TLegendEntry::Revisit:
				dashedPolyline(
				    img, {c - cv::Point2d(12, 0), c + cv::Point2d(12, 0)},
				    kRevisitColor, 4, 7, 4);
				break;
			case TLegendEntry::Explored:
				aaLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0),
				    kExploredColor, 2);
				break;
			case TLegendEntry::Unexplored:
				dottedLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0),
				    kUnexploredColor, 6, 1.6);
				break;
			case TLegendEntry::Reference:
				cv::rectangle(
				    img, cv::Point(cvRound(sx) - 6, y - 6),
				    cv::Point(cvRound(sx) + 6, y + 6), kBlack, 2, cv::LINE_AA);
				break;
			case TLegendEntry::ReferenceEdge:
				aaLine(
				    img, c - cv::Point2d(12, 0), c + cv::Point2d(12, 0), kBlack,
				    1);
				break;
		}
		if (e.kind == TLegendEntry::Header)
			cv::putText(
			    img, e.text, {x0 + 8, y + 5}, kFont, 0.45, kBlack, 1,
			    cv::LINE_AA);
		else
			cv::putText(
			    img, e.text, {x0 + 42, y + 5}, kFont, 0.42, kTextColor, 1,
			    cv::LINE_AA);
		y += kLegendRowPx;
	}
}

void drawScaleBar(cv::Mat& img, const TPngMapping& m)
{
	// 1 m blocks, 5 m long; 10 / 50 m (and so on) on big maps, where the
	// bar would be under a quarter of the map width
	double unit = 1;  // [m]
	while (unit * m.scale < 4 || 50 * unit * m.scale <= 0.25 * m.mapArea.width)
		unit *= 10;
	const int unitPx = std::max(1, cvRound(unit * m.scale));
	const int avail = std::max(m.mapArea.width, 120);
	const int nUnits = 5 * unitPx <= avail ? 5 : 1;
	const int x0 = std::max(10, m.mapArea.x), h = 6;
	const int y0 = m.height - 26;
	for (int i = 0; i < nUnits; i++)
		cv::rectangle(
		    img, {x0 + i * unitPx, y0}, {x0 + (i + 1) * unitPx, y0 + h},
		    i % 2 ? kWhite : kBlack, cv::FILLED);
	cv::rectangle(img, {x0, y0}, {x0 + nUnits * unitPx, y0 + h}, kBlack, 1);
	const auto label = [&](double v, int px, bool withUnit)
	{
		const std::string s = mrpt::format("%g", v) + (withUnit ? " m" : "");
		cv::putText(
		    img, s, {px - 3, y0 + h + 14}, kFont, 0.38, kTextColor, 1,
		    cv::LINE_AA);
	};
	label(0, x0, false);
	label(unit, x0 + unitPx, nUnits == 1);
	if (nUnits == 5)
		label(5 * unit, x0 + 5 * unitPx, true);
}

void drawTitle(cv::Mat& img, const TMapRenderData& d, const TPngMapping& m)
{
	cv::rectangle(
	    img, {0, 0}, {m.width - 1, m.titleHeight - 1},
	    cv::Scalar(245, 245, 245), cv::FILLED);
	cv::line(
	    img, {0, m.titleHeight - 1}, {m.width - 1, m.titleHeight - 1},
	    cv::Scalar(200, 200, 200), 1);
	size_t nRevisit = 0;
	for (const auto& e : d.graph.edges)
		if (e.revisit)
			nRevisit++;
	const std::string title = d.title.empty() ? "gvgmap" : d.title;
	cv::putText(img, title, {12, 22}, kFont, 0.65, kBlack, 2, cv::LINE_AA);
	const std::string stats = mrpt::format(
	    "%zu nodes, %zu edges (%zu revisit), %zu unexplored exits, %zu laser "
	    "points | %.3f m/px",
	    d.graph.nodes.size(), d.graph.edges.size(), nRevisit,
	    d.graph.countUnexploredExits(), d.scanPoints.size(), 1.0 / m.scale);
	cv::putText(img, stats, {12, 42}, kFont, 0.42, kTextColor, 1, cv::LINE_AA);
}

void writeFileAtomically(
    const std::string& path, const std::vector<uchar>& bytes)
{
	const std::string tmp = path + ".tmp";
	{
		std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
		if (!f)
			THROW_EXCEPTION_FMT("Cannot write '%s'", tmp.c_str());
		f.write(
		    reinterpret_cast<const char*>(bytes.data()),
		    static_cast<std::streamsize>(bytes.size()));
		f.close();
		if (!f)
			THROW_EXCEPTION_FMT("Error writing '%s'", tmp.c_str());
	}
	std::error_code ec;
	std::filesystem::rename(tmp, path, ec);
	if (ec)
	{
		std::filesystem::remove(tmp, ec);
		THROW_EXCEPTION_FMT(
		    "Cannot rename '%s' to '%s'", tmp.c_str(), path.c_str());
	}
}
}  // namespace

void TMapBounds::add(const TPoint2D& p)
{
	if (!std::isfinite(p.x) || !std::isfinite(p.y))
		return;
	if (empty)
	{
		min = max = p;
		empty = false;
		return;
	}
	min.x = std::min(min.x, p.x);
	min.y = std::min(min.y, p.y);
	max.x = std::max(max.x, p.x);
	max.y = std::max(max.y, p.y);
}

mrpt::img::TColor colorForType(laser::TMeetPointType t)
{
	const auto i = static_cast<size_t>(t);
	return i < kNumTypes ? kTypeColors[i] : kTypeColors[0];
}

cv::Scalar colorForTypeBgr(laser::TMeetPointType t)
{
	const auto c = colorForType(t);
	return cv::Scalar(c.B, c.G, c.R);
}

std::vector<TPoint2D> edgePolylineInMap(
    const gvg::TGvgGraph& g, const gvg::TGvgEdge& e)
{
	const auto* a = g.node(e.from);
	const auto* b = g.node(e.to);
	if (!a || !b)
		return {};
	std::vector<TPoint2D> out;
	out.reserve(e.polyline.size() + 2);
	out.emplace_back(a->mapPose.x, a->mapPose.y);
	for (const auto& p : e.polyline)
		out.push_back(a->mapPose.composePoint(p));
	out.emplace_back(b->mapPose.x, b->mapPose.y);
	return out;
}

std::vector<TPoint2D> openSpacePolygonInMap(
    const gvg::TGvgGraph& g, const gvg::TOpenSpace& s,
    const std::vector<TPoint2D>& poly)
{
	const auto* a = g.node(s.anchor);
	if (!a)
		return {};
	std::vector<TPoint2D> out;
	out.reserve(poly.size());
	for (const auto& p : poly)
		out.push_back(a->mapPose.composePoint(p));
	return out;
}

double exitBearingInMap(const gvg::TMeetPoint& n, const gvg::TExit& x)
{
	return mrpt::math::wrapToPi(x.bearing + n.mapPose.phi - n.pose.phi);
}

TMapBounds computeMapBounds(const TMapRenderData& d)
{
	TMapBounds b;
	for (const auto& n : d.graph.nodes)
	{
		const double r = std::max(n.clearance, kExitBoundsMargin);
		b.add(n.mapPose.x - r, n.mapPose.y - r);
		b.add(n.mapPose.x + r, n.mapPose.y + r);
	}
	for (const auto& e : d.graph.edges)
		for (const auto& p : edgePolylineInMap(d.graph, e))
			b.add(p);
	for (const auto& s : d.graph.openSpaces)
		for (const auto& p : openSpacePolygonInMap(d.graph, s, s.outline))
			b.add(p);
	for (const auto& p : d.trajectory)
		b.add(p.x, p.y);
	for (const auto& p : d.truthTrajectory)
		b.add(p.x, p.y);
	for (const auto& p : d.scanPoints)
		b.add(p);
	for (const auto& p : d.referenceJunctions)
		b.add(p);
	for (const auto& l : d.referenceEdges)
		for (const auto& p : l)
			b.add(p);
	return b;
}

TPngMapping computePngMapping(const TMapRenderData& d, const TPngOptions& o)
{
	ASSERT_GT_(o.resolution, 0);
	ASSERT_GT_(o.max_size_px, 16);
	ASSERT_GE_(o.margin_px, 0);

	TMapBounds b = computeMapBounds(d);
	if (b.empty)
	{
		b.add(-1, -1);
		b.add(1, 1);
	}
	// Never a degenerate extent (a single node, a straight corridor...).
	for (auto [lo, hi] :
	     {std::pair<double*, double*>{&b.min.x, &b.max.x},
	      std::pair<double*, double*>{&b.min.y, &b.max.y}})
	{
		const double grow = std::max(0.0, kMinExtent - (*hi - *lo)) / 2;
		*lo -= grow;
		*hi += grow;
	}

	const int M = std::min(o.margin_px, o.max_size_px / 4);
	int legendW = o.draw_legend ? kLegendWidthPx : 0;
	int titleH = kTitleBandPx;
	if (o.max_size_px - 2 * M - legendW < 64)
		legendW = 0;
	if (o.max_size_px - 2 * M - titleH < 64)
		titleH = 0;
	const int legendH = legendW ? legendHeightPx(d) + 16 : 0;
	if (legendW && titleH + legendH > o.max_size_px)
		legendW = 0;

	const int availH = std::max(8, o.max_size_px - 2 * M - titleH);
	// Labels run right of their node: reserve what spills past the right
	// margin (two passes, since the spill depends on the scale).
	int labelSpill = 0;
	double scale = 1.0 / o.resolution;
	int availW = 8;
	for (int pass = 0; pass < 2; pass++)
	{
		availW = std::max(8, o.max_size_px - 2 * M - legendW - labelSpill);
		scale = std::min(1.0 / o.resolution, availW / b.width());
		scale = std::min(scale, availH / b.height());
		if (!o.draw_labels || pass == 1)
			break;
		for (const auto& n : d.graph.nodes)
		{
			const int textW = labelWidthPx(n);
			const double end = (n.mapPose.x - b.max.x) * scale +
			                   nodeCorePx(scale, n.clearance) + 4 + textW + 4;
			labelSpill = std::max(labelSpill, int(std::ceil(end)) - M);
		}
		labelSpill = std::clamp(labelSpill, 0, availW / 2);
	}

	TPngMapping m;
	m.scale = scale;
	const int mapW = std::min(availW, int(std::ceil(b.width() * scale)));
	const int mapH = std::min(availH, int(std::ceil(b.height() * scale)));
	m.width = 2 * M + mapW + labelSpill + legendW;
	m.width = std::max(m.width, std::min(o.max_size_px, kMinWidthPx));
	m.height = std::max(titleH + 2 * M + mapH, legendW ? titleH + legendH : 0);
	m.mapArea = cv::Rect(M, titleH + M, mapW, mapH);
	m.legendX = legendW ? m.width - legendW : -1;
	m.titleHeight = titleH;
	m.origin.x = b.min.x - M / scale;
	m.origin.y = b.max.y - (m.height - titleH - M) / scale;
	return m;
}

cv::Mat renderMapImage(const TMapRenderData& d, const TPngOptions& o)
{
	const TPngMapping m = computePngMapping(d, o);
	cv::Mat img(m.height, m.width, CV_8UC3, kWhite);
	const auto px = [&m](const TPoint2D& p) { return m.toPixel(p); };
	const auto& nodes = d.graph.nodes;

	// 1) laser points: one pixel each (there may be a million of them)
	for (const auto& p : d.scanPoints)
	{
		const cv::Point2d q = px(p);
		const int u = cvRound(q.x), v = cvRound(q.y);
		if (u >= 0 && v >= 0 && u < m.width && v < m.height)
			img.at<cv::Vec3b>(v, u) = cv::Vec3b(175, 175, 175);
	}

	// 1b) open spaces: filled (holes cut out), blended 30 %, outlined
	if (!d.graph.openSpaces.empty())
	{
		const cv::Scalar c = colorForTypeBgr(laser::TMeetPointType::OpenSpace);
		std::vector<std::vector<cv::Point>> polys;
		for (const auto& s : d.graph.openSpaces)
		{
			std::vector<const std::vector<TPoint2D>*> parts = {&s.outline};
			for (const auto& h : s.holes)
				parts.push_back(&h);
			for (const auto* part : parts)
			{
				std::vector<cv::Point> q;
				for (const auto& p : openSpacePolygonInMap(d.graph, s, *part))
					q.push_back(sp(px(p)));
				polys.push_back(std::move(q));
			}
		}
		cv::Mat overlay = img.clone();
		cv::fillPoly(overlay, polys, c, cv::LINE_AA, kShift);
		cv::addWeighted(overlay, 0.3, img, 0.7, 0, img);
		cv::polylines(img, polys, true, c, 1, cv::LINE_AA, kShift);
	}

	// 2) clearance discs, blended 25 % over what is below
	if (!nodes.empty())
	{
		cv::Mat overlay = img.clone();
		for (const auto& n : nodes)
			aaDisc(
			    overlay, px({n.mapPose.x, n.mapPose.y}),
			    nodeDiscPx(m.scale, n.clearance), colorForTypeBgr(n.type));
		cv::addWeighted(overlay, 0.25, img, 0.75, 0, img);
		for (const auto& n : nodes)
			aaDisc(
			    img, px({n.mapPose.x, n.mapPose.y}),
			    nodeDiscPx(m.scale, n.clearance), colorForTypeBgr(n.type), 1);
	}

	// 3) paths
	const auto drawPath = [&](const std::vector<mrpt::math::TPose2D>& path,
	                          const cv::Scalar& c, int thickness)
	{
		if (path.size() < 2)
			return;
		std::vector<cv::Point> pts;
		pts.reserve(path.size());
		for (const auto& p : path)
			pts.push_back(sp(px({p.x, p.y})));
		cv::polylines(img, pts, false, c, thickness, cv::LINE_AA, kShift);
	};
	drawPath(d.truthTrajectory, kTruthColor, 1);
	drawPath(d.trajectory, kTrajColor, m.scale >= 15 ? 2 : 1);

	// reference edges, under the GVG edges so both stay visible
	for (const auto& l : d.referenceEdges)
	{
		std::vector<cv::Point> ipts;
		for (const auto& p : l)
			ipts.push_back(sp(px(p)));
		cv::polylines(img, ipts, false, kBlack, 1, cv::LINE_AA, kShift);
	}

	// 4) GVG edges
	const int edgeT = m.scale >= 8 ? 4 : 3;
	for (const auto& e : d.graph.edges)
	{
		const auto poly = edgePolylineInMap(d.graph, e);
		std::vector<cv::Point2d> pts;
		for (const auto& p : poly)
			pts.push_back(px(p));
		if (e.revisit)
		{
			dashedPolyline(img, pts, kRevisitColor, edgeT, 12, 7);
			continue;
		}
		std::vector<cv::Point> ipts;
		for (const auto& p : pts)
			ipts.push_back(sp(p));
		cv::polylines(img, ipts, false, kEdgeColor, edgeT, cv::LINE_AA, kShift);
	}

	// 5) exits, 6) node cores
	for (const auto& n : nodes)
	{
		if (!o.draw_exits)
			break;
		const cv::Point2d c = px({n.mapPose.x, n.mapPose.y});
		const double core = nodeCorePx(m.scale, n.clearance);
		const double len = std::clamp(1.0 * m.scale, 14.0, 36.0);
		for (const auto& x : n.exits)
		{
			const double a = exitBearingInMap(n, x);
			const cv::Point2d dir(std::cos(a), -std::sin(a));
			const cv::Point2d p0 = c + dir * (core + 1),
			                  p1 = c + dir * (core + len);
			if (x.explored)
				aaLine(img, p0, p1, kExploredColor, 2);
			else
				dottedLine(img, p0 + dir * 2, p1, kUnexploredColor, 6, 1.6);
		}
	}
	for (const auto& n : nodes)
	{
		const cv::Point2d c = px({n.mapPose.x, n.mapPose.y});
		const double core = nodeCorePx(m.scale, n.clearance);
		aaDisc(img, c, core, colorForTypeBgr(n.type));
		aaDisc(img, c, core, kBlack, 1);
	}

	// 7) reference junctions: hollow squares
	for (const auto& r : d.referenceJunctions)
	{
		const cv::Point2d c = px(r);
		const cv::Point2d h(7, 7);
		cv::rectangle(
		    img, sp(c - h), sp(c + h), kBlack, 2, cv::LINE_AA, kShift);
	}

	// 8) labels: first free spot among upper-right, lower-right, upper-left,
	// lower-left of the node (free = no earlier label, no node core)
	if (o.draw_labels)
	{
		std::vector<cv::Rect> taken;
		for (const auto& n : nodes)
		{
			const cv::Point2d c = px({n.mapPose.x, n.mapPose.y});
			const int r = cvRound(nodeCorePx(m.scale, n.clearance));
			taken.emplace_back(
			    cvRound(c.x) - r, cvRound(c.y) - r, 2 * r + 1, 2 * r + 1);
		}
		const cv::Rect image(0, 0, m.width, m.height);
		for (const auto& n : nodes)
		{
			const cv::Point2d c = px({n.mapPose.x, n.mapPose.y});
			const int r = cvRound(nodeCorePx(m.scale, n.clearance));
			const std::string s = nodeLabel(n);
			int base = 0;
			const cv::Size ts =
			    cv::getTextSize(s, kFont, kLabelFontScale, 1, &base);
			const int cx = cvRound(c.x), cy = cvRound(c.y);
			const std::array<cv::Point, 4> origins = {
			    cv::Point(cx + r + 4, cy - r - 2),
			    cv::Point(cx + r + 4, cy + r + 2 + ts.height),
			    cv::Point(cx - r - 4 - ts.width, cy - r - 2),
			    cv::Point(cx - r - 4 - ts.width, cy + r + 2 + ts.height)};
			cv::Point org = origins[0];
			for (const auto& cand : origins)
			{
				const cv::Rect box(
				    cand.x - 2, cand.y - ts.height - 2, ts.width + 4,
				    ts.height + base + 4);
				if ((box & image) != box)
					continue;
				const bool clash = std::any_of(
				    taken.begin(), taken.end(),
				    [&](const cv::Rect& t) { return (t & box).area() > 0; });
				if (clash)
					continue;
				org = cand;
				break;
			}
			taken.emplace_back(
			    org.x - 2, org.y - ts.height - 2, ts.width + 4,
			    ts.height + base + 4);
			boxedText(img, s, org, kLabelFontScale, kTextColor);
		}
	}

	// 9) decorations
	drawScaleBar(img, m);
	if (m.titleHeight > 0)
		drawTitle(img, d, m);
	if (m.legendX >= 0)
		drawLegend(img, d, m);
	return img;
}

void writePngAtomically(const cv::Mat& img, const std::string& path)
{
	std::vector<uchar> buf;
	if (!cv::imencode(".png", img, buf))
		THROW_EXCEPTION_FMT("PNG encoding failed for '%s'", path.c_str());
	writeFileAtomically(path, buf);
}

void writeMapPng(
    const TMapRenderData& d, const std::string& path, const TPngOptions& o)
{
	writePngAtomically(renderMapImage(d, o), path);
}

}  // namespace gvgmap::topo
