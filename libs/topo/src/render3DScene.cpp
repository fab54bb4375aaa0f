#include <gvgmap/topo/render.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/core/format.h>
#include <mrpt/opengl/CBox.h>
#include <mrpt/opengl/CGridPlaneXY.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSphere.h>
#include <mrpt/opengl/CText.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace gvgmap::topo
{
using namespace mrpt::opengl;
using mrpt::img::TColor;

namespace
{
constexpr double kScanZ = 0.01;  // [m]
constexpr double kPathZ = 0.02;
constexpr double kEdgeZ = 0.05;
constexpr double kNodeZ = 0.30;
constexpr double kLabelZ = 0.55;
constexpr float kNodeRadius = 0.15f;
constexpr double kExitLength = 0.8;  // beyond the sphere [m]
constexpr double kRefHalfSide = 0.3;

const TColor kScanColor(215, 215, 215);  // light grey on the grey canvas
const TColor kTrajColor(30, 80, 230);
const TColor kTruthColor(0, 160, 60);
const TColor kEdgeColor(220, 110, 0);
const TColor kRevisitColor(200, 0, 160);
const TColor kExploredColor(90, 90, 90);
const TColor kUnexploredColor(220, 30, 30);
const TColor kTextColor(20, 20, 20);

CSetOfLines::Ptr makeLines(
    const std::string& name, const TColor& c, float width)
{
	auto l = CSetOfLines::Create();
	l->setName(name);
	l->setColor_u8(c);
	l->setLineWidth(width);
	return l;
}

void appendPath(
    CSetOfLines& l, const std::vector<mrpt::math::TPose2D>& path, double z)
{
	for (size_t i = 1; i < path.size(); i++)
		l.appendLine(path[i - 1].x, path[i - 1].y, z, path[i].x, path[i].y, z);
}

CText::Ptr makeText(
    const std::string& name, const std::string& s, double x, double y, double z,
    const TColor& c)
{
	auto t = CText::Create(s);
	t->setName(name);
	t->setLocation(x, y, z);
	t->setColor_u8(c);
	return t;
}
}  // namespace

std::shared_ptr<COpenGLScene> buildMap3DScene(const TMapRenderData& d)
{
	auto scene = COpenGLScene::Create();
	auto view = scene->getViewport("main");
	ASSERT_(view);

	TMapBounds b = computeMapBounds(d);
	if (b.empty)
	{
		b.add(-5, -5);
		b.add(5, 5);
	}
	const double extent = std::max({b.width(), b.height(), 2.0});
	const double freq = extent <= 100 ? 1.0 : (extent <= 500 ? 5.0 : 10.0);
	const double gx0 = std::floor(b.min.x / freq) * freq - freq;
	const double gx1 = std::ceil(b.max.x / freq) * freq + freq;
	const double gy0 = std::floor(b.min.y / freq) * freq - freq;
	const double gy1 = std::ceil(b.max.y / freq) * freq + freq;

	// Legend column right of the grid: row spacing [m], width estimate [m]
	const double legendStep = std::max(0.6, extent / 25);
	const double legendWidth = 8 * legendStep;

	// Ground grid
	{
		auto g = CGridPlaneXY::Create(gx0, gx1, gy0, gy1, 0, freq, 1.0f);
		g->setName("ground_grid");
		g->setColor_u8(TColor(140, 140, 140));
		scene->insert(g);
	}

	// Laser points
	{
		auto pc = CPointCloud::Create();
		pc->setName("scan_points");
		pc->setColor_u8(kScanColor);
		pc->setPointSize(1.0f);
		// (not setAllPointsFast(): it self-deadlocks in MRPT 2.5.8)
		std::vector<float> xs, ys, zs;
		xs.reserve(d.scanPoints.size());
		ys.reserve(d.scanPoints.size());
		for (const auto& p : d.scanPoints)
		{
			xs.push_back(static_cast<float>(p.x));
			ys.push_back(static_cast<float>(p.y));
		}
		zs.assign(xs.size(), static_cast<float>(kScanZ));
		pc->setAllPoints(xs, ys, zs);
		scene->insert(pc);
	}

	// Paths
	if (d.truthTrajectory.size() >= 2)
	{
		auto l = makeLines("truth_trajectory", kTruthColor, 1.0f);
		appendPath(*l, d.truthTrajectory, kPathZ);
		scene->insert(l);
	}
	if (d.trajectory.size() >= 2)
	{
		auto l = makeLines("trajectory", kTrajColor, 2.0f);
		appendPath(*l, d.trajectory, kPathZ);
		scene->insert(l);
	}

	// Open spaces: outlines and holes on the floor
	if (!d.graph.openSpaces.empty())
	{
		auto l = makeLines(
		    "open_spaces", colorForType(laser::TMeetPointType::OpenSpace),
		    2.0f);
		for (const auto& s : d.graph.openSpaces)
		{
			std::vector<const std::vector<mrpt::math::TPoint2D>*> parts = {
			    &s.outline};
			for (const auto& h : s.holes)
				parts.push_back(&h);
			for (const auto* part : parts)
			{
				const auto poly = openSpacePolygonInMap(d.graph, s, *part);
				for (size_t i = 0; i < poly.size(); i++)
				{
					const auto& a = poly[i];
					const auto& b = poly[(i + 1) % poly.size()];
					l->appendLine(a.x, a.y, kPathZ, b.x, b.y, kPathZ);
				}
			}
		}
		scene->insert(l);
	}

	// GVG edges (normal and revisit ones in two line sets)
	{
		auto normal = makeLines("gvg_edges", kEdgeColor, 3.0f);
		auto revisit = makeLines("gvg_revisit_edges", kRevisitColor, 3.0f);
		for (const auto& e : d.graph.edges)
		{
			const auto poly = edgePolylineInMap(d.graph, e);
			auto& l = e.revisit ? *revisit : *normal;
			for (size_t i = 1; i < poly.size(); i++)
				l.appendLine(
				    poly[i - 1].x, poly[i - 1].y, kEdgeZ, poly[i].x, poly[i].y,
				    kEdgeZ);
		}
		if (!normal->empty())
			scene->insert(normal);
		if (!revisit->empty())
			scene->insert(revisit);
	}

	// Nodes: stems, spheres, exits, labels
	auto stems = makeLines("node_stems", TColor(120, 120, 120), 1.0f);
	auto explored = makeLines("exits_explored", kExploredColor, 2.0f);
	auto unexplored = makeLines("exits_unexplored", kUnexploredColor, 2.0f);
	for (const auto& n : d.graph.nodes)
	{
		const double x = n.mapPose.x, y = n.mapPose.y;
		stems->appendLine(x, y, kEdgeZ, x, y, kNodeZ - kNodeRadius);
		for (const auto& ex : n.exits)
		{
			const double a = exitBearingInMap(n, ex);
			const double c = std::cos(a), s = std::sin(a);
			const double r0 = kNodeRadius, r1 = kNodeRadius + kExitLength;
			(ex.explored ? explored : unexplored)
			    ->appendLine(
			        x + r0 * c, y + r0 * s, kNodeZ, x + r1 * c, y + r1 * s,
			        kNodeZ);
		}
		auto sph = CSphere::Create(kNodeRadius, 16, 16);
		sph->setName(mrpt::format("N%u", static_cast<unsigned>(n.id)));
		sph->setLocation(x, y, kNodeZ);
		sph->setColor_u8(colorForType(n.type));
		scene->insert(sph);
		scene->insert(makeText(
		    mrpt::format("N%u_label", static_cast<unsigned>(n.id)),
		    mrpt::format(
		        "N%u %s d%u", static_cast<unsigned>(n.id),
		        laser::toString(n.type), static_cast<unsigned>(n.degree)),
		    x + 0.2, y + 0.2, kLabelZ, kTextColor));
	}
	if (!stems->empty())
		scene->insert(stems);
	if (!explored->empty())
		scene->insert(explored);
	if (!unexplored->empty())
		scene->insert(unexplored);

	// Evaluation reference junctions: hollow squares on the ground
	if (!d.referenceJunctions.empty())
	{
		auto l = makeLines("reference_junctions", TColor(0, 0, 0), 2.0f);
		const double h = kRefHalfSide, z = kEdgeZ;
		for (const auto& r : d.referenceJunctions)
		{
			l->appendLine(r.x - h, r.y - h, z, r.x + h, r.y - h, z);
			l->appendLine(r.x + h, r.y - h, z, r.x + h, r.y + h, z);
			l->appendLine(r.x + h, r.y + h, z, r.x - h, r.y + h, z);
			l->appendLine(r.x - h, r.y + h, z, r.x - h, r.y - h, z);
		}
		scene->insert(l);
	}

	if (!d.referenceEdges.empty())
	{
		auto l = makeLines("reference_edges", TColor(0, 0, 0), 1.0f);
		for (const auto& pl : d.referenceEdges)
			for (size_t i = 1; i < pl.size(); i++)
				l->appendLine(
				    pl[i - 1].x, pl[i - 1].y, kPathZ, pl[i].x, pl[i].y, kPathZ);
		scene->insert(l);
	}

	// Legend of the types present, right of the map; title above it
	{
		std::array<size_t, 12> count{};
		for (const auto& n : d.graph.nodes)
			if (static_cast<size_t>(n.type) < count.size())
				count[static_cast<size_t>(n.type)]++;
		const double step = legendStep;
		const double lx = gx1 + step;
		double ly = gy1 - step;
		scene->insert(makeText(
		    "legend_title", "meet-point types", lx, ly, 0, kTextColor));
		for (size_t i = 0; i < count.size(); i++)
		{
			if (!count[i])
				continue;
			ly -= step;
			const auto t = static_cast<laser::TMeetPointType>(i);
			const double h = 0.3 * step;
			auto box = CBox::Create(
			    mrpt::math::TPoint3D(lx - h, ly - h, 0),
			    mrpt::math::TPoint3D(lx + h, ly + h, 0.05));
			box->setName(mrpt::format("legend_box_%s", laser::toString(t)));
			box->setColor_u8(colorForType(t));
			scene->insert(box);
			scene->insert(makeText(
			    mrpt::format("legend_%s", laser::toString(t)),
			    mrpt::format("%s (%zu)", laser::toString(t), count[i]),
			    lx + 2 * h, ly - h, 0, kTextColor));
		}
		scene->insert(makeText(
		    "title", d.title.empty() ? std::string("gvgmap") : d.title, gx0,
		    gy1 + step, 0, kTextColor));
	}

	// A camera framing the whole map, used by SceneViewer3D (followCamera)
	{
		auto& cam = view->getCamera();
		const double x1 = gx1 + legendWidth;
		cam.setPointingAt(0.5 * (gx0 + x1), 0.5 * (gy0 + gy1), 0.0);
		cam.setZoomDistance(
		    static_cast<float>(1.3 * std::max(x1 - gx0, gy1 - gy0) + 3));
		cam.setAzimuthDegrees(-90);
		cam.setElevationDegrees(65);
		scene->enableFollowCamera(true);
	}
	return scene;
}

void writeMap3DScene(const TMapRenderData& d, const std::string& path)
{
	const auto scene = buildMap3DScene(d);
	const std::string tmp = path + ".tmp";
	if (!scene->saveToFile(tmp))
	{
		std::error_code ec;
		std::filesystem::remove(tmp, ec);
		THROW_EXCEPTION_FMT("Cannot write 3D scene '%s'", tmp.c_str());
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

}  // namespace gvgmap::topo
