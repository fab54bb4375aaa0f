/* gvgmap: pictures of a built GVG map (Hayet et al. IROS 2002, figures 5-7
 * show the kind of top view produced here).
 *
 * Two renderers share one data bundle (TMapRenderData) and one colour per
 * meet-point type (colorForType(), figure 1 models):
 *  - writeMapPng(): an OpenCV top view, x right / y up, auto-fitted to the
 *    bounds of everything drawn. Layers, bottom to top: laser points (light
 *    grey), node clearance discs (translucent, type colour), ground truth
 *    path (thin green), robot path (blue), GVG edges (thick dark orange;
 *    revisit / loop-closing edges dashed purple), exits (solid grey =
 *    explored, dotted red = unexplored), node cores (type colour, black
 *    rim), evaluation reference junctions (hollow black squares) and
 *    reference edges (thin black, drawn under the GVG edges), labels
 *    "N<id> <type> d<degree>", then a 1 m / 5 m scale bar, the title band
 *    and a legend panel on the right.
 *  - writeMap3DScene(): an mrpt::opengl scene for SceneViewer3D with the same
 *    content (ground grid, CPointCloud, CSetOfLines, one CSphere per node,
 *    CText labels, a legend of the types present).
 * Both write atomically: to "<path>.tmp", then std::filesystem::rename. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/laser/types.h>
#include <mrpt/img/TColor.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mrpt::opengl
{
class COpenGLScene;
}

namespace gvgmap::topo
{
/** Everything drawn in a map picture. All geometry in the map frame, except
 * edge polylines (in the from-node frame, see edgePolylineInMap()) and exit
 * bearings (odometry frame, see exitBearingInMap()). */
struct TMapRenderData
{
	/** Nodes are drawn at mapPose; edge polylines are in the from-node frame
	 * (composed with the from-node mapPose). */
	gvg::TGvgGraph graph;
	std::vector<mrpt::math::TPose2D> trajectory;  //!< robot path, map frame
	/** Laser points, map frame (already decimated, may be ~1e6 points). */
	std::vector<mrpt::math::TPoint2D> scanPoints;
	std::vector<mrpt::math::TPose2D> truthTrajectory;  //!< optional
	/** Optional evaluation reference, drawn as hollow squares. */
	std::vector<mrpt::math::TPoint2D> referenceJunctions;
	/** Optional reference paths (e.g. the true GVG edges), map frame, drawn
	 * as thin black lines under the GVG edges. */
	std::vector<std::vector<mrpt::math::TPoint2D>> referenceEdges;
	std::string title;
};

/** Options of writeMapPng(). */
struct TPngOptions
{
	double resolution = 0.05;  //!< [m/px], default 0.05; made coarser if the
	                           //!< image would exceed max_size_px
	int max_size_px = 2400;    //!< max image width and height [px], def. 2400
	int margin_px = 40;  //!< blank border around the map area [px], def. 40
	bool draw_labels = true;  //!< "N<id> <type> d<degree>" beside each node
	bool draw_exits = true;   //!< short ticks along each exit bearing
	bool draw_legend = true;  //!< legend panel (right of the map area)
};

/** Metres <-> pixels of a writeMapPng() image. Pixel (u, v) with u to the
 * right, v down; `origin` is the map point at the image's bottom-left
 * corner (u = 0, v = height). The pixel index of a map point is
 * cvRound(toPixel(p)). */
struct TPngMapping
{
	double scale = 20;            //!< [px/m]
	mrpt::math::TPoint2D origin;  //!< [m]
	int width = 0, height = 0;    //!< whole image [px]
	/** Map area (no margins, title band, legend panel) [px]. */
	cv::Rect mapArea;
	/** Left edge of the legend panel [px], or -1 when there is none. */
	int legendX = -1;
	int titleHeight = 0;  //!< title band at the top [px], 0 when none

	cv::Point2d toPixel(const mrpt::math::TPoint2D& p) const
	{
		return {(p.x - origin.x) * scale, height - (p.y - origin.y) * scale};
	}
	mrpt::math::TPoint2D toMap(const cv::Point2d& px) const
	{
		return {origin.x + px.x / scale, origin.y + (height - px.y) / scale};
	}
};

/** Axis-aligned bounds of a map [m]. */
struct TMapBounds
{
	mrpt::math::TPoint2D min{0, 0}, max{0, 0};
	bool empty = true;

	void add(const mrpt::math::TPoint2D& p);
	void add(double x, double y) { add(mrpt::math::TPoint2D(x, y)); }
	double width() const { return empty ? 0 : max.x - min.x; }
	double height() const { return empty ? 0 : max.y - min.y; }
};

/** One fixed colour per meet-point type (figure 1), shared by the PNG and
 * the 3D renderers. Opaque (A = 255), all 12 types distinct. */
mrpt::img::TColor colorForType(laser::TMeetPointType t);
/** The same colour for OpenCV drawing (B, G, R). */
cv::Scalar colorForTypeBgr(laser::TMeetPointType t);

/** An edge polyline in the map frame: the from-node map position, the
 * polyline points composed with the from-node mapPose, then the to-node map
 * position. Empty if an end node does not exist. */
std::vector<mrpt::math::TPoint2D> edgePolylineInMap(
    const gvg::TGvgGraph& g, const gvg::TGvgEdge& e);
/** A polygon of an open space (outline or hole, in its anchor node's
 * frame) in the map frame. */
std::vector<mrpt::math::TPoint2D> openSpacePolygonInMap(
    const gvg::TGvgGraph& g, const gvg::TOpenSpace& s,
    const std::vector<mrpt::math::TPoint2D>& poly);

/** Exit bearing in the map frame [rad]: the odometry-frame bearing rotated by
 * the node's layout correction (mapPose.phi - pose.phi), wrapped to
 * [-pi, pi]. */
double exitBearingInMap(const gvg::TMeetPoint& n, const gvg::TExit& x);

/** Bounds of everything drawn: nodes (with their clearance), edges, paths,
 * scan points, reference junctions and reference edges. */
TMapBounds computeMapBounds(const TMapRenderData& d);

/** The pixel mapping writeMapPng() uses for these data and options: scale =
 * 1 / resolution unless the picture would exceed max_size_px. */
TPngMapping computePngMapping(
    const TMapRenderData& d, const TPngOptions& opts = TPngOptions());

/** Draws the top view (BGR, CV_8UC3), sized as computePngMapping(). */
cv::Mat renderMapImage(
    const TMapRenderData& d, const TPngOptions& opts = TPngOptions());

/** `img` encoded as PNG, written to path + ".tmp" and renamed to path.
 * Throws std::exception on failure (e.g. missing directory). */
void writePngAtomically(const cv::Mat& img, const std::string& path);

/** renderMapImage() encoded as PNG, written to path + ".tmp" and renamed to
 * path. Throws std::exception on failure (e.g. missing directory). */
void writeMapPng(
    const TMapRenderData& d, const std::string& path,
    const TPngOptions& opts = TPngOptions());

/** The 3D view: "main" viewport with a ground grid (CGridPlaneXY), scans
 * (grey CPointCloud, point size 1), trajectory (blue CSetOfLines), truth
 * (green), GVG edges (orange CSetOfLines, width 3, z = 0.05; revisit edges
 * purple), one CSphere per node (type colour, radius 0.15, z = 0.3, named
 * "N<id>"), CText labels above them, exits (CSetOfLines at z = 0.3),
 * reference junctions (black squares) and edges (thin black lines), a
 * legend of the types present and a camera (followCamera) that frames the
 * whole map. */
std::shared_ptr<mrpt::opengl::COpenGLScene> buildMap3DScene(
    const TMapRenderData& d);

/** buildMap3DScene() saved with COpenGLScene::saveToFile (gz-compressed
 * CArchive) to path + ".tmp", renamed to path. Use a ".3Dscene" extension
 * for SceneViewer3D. Throws std::exception on failure. */
void writeMap3DScene(const TMapRenderData& d, const std::string& path);

}  // namespace gvgmap::topo
