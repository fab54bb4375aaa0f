/* JSON export of a GVG map, written by hand (no JSON dependency). */
#include <gvgmap/topo/exporters.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include <gvgmap/topo/textIo.h>
#include <mrpt/poses/CPose2D.h>
#include "internal.h"

namespace gvgmap::topo
{
namespace
{
void num(std::string& o, double v)
{
	o += jsonNumber(v);
}

void num(std::string& o, uint32_t v)
{
	o += std::to_string(v);
}
void num(std::string& o, int32_t v)
{
	o += std::to_string(v);
}
void boolean(std::string& o, bool v)
{
	o += v ? "true" : "false";
}

void str(std::string& o, const std::string& s)
{
	o += jsonQuote(s);
}

void key(std::string& o, const char* k)
{
	str(o, k);
	o += ": ";
}

void pose(std::string& o, const mrpt::math::TPose2D& p)
{
	o += "{";
	key(o, "x");
	num(o, p.x);
	o += ", ";
	key(o, "y");
	num(o, p.y);
	o += ", ";
	key(o, "yaw");
	num(o, p.phi);
	o += "}";
}

void node(std::string& o, const gvg::TMeetPoint& n)
{
	o += "{";
	key(o, "id");
	num(o, n.id);
	o += ", ";
	key(o, "type");
	str(o, laser::toString(n.type));
	o += ", ";
	key(o, "degree");
	num(o, n.degree);
	o += ", ";
	key(o, "pose");
	pose(o, n.mapPose);
	o += ", ";
	key(o, "odom_pose");
	pose(o, n.pose);
	o += ", ";
	key(o, "clearance");
	num(o, n.clearance);
	o += ", ";
	key(o, "observations");
	num(o, n.observations);
	o += ", ";
	key(o, "visits");
	num(o, n.visits);
	o += ", ";
	key(o, "first_seen");
	num(o, n.firstSeen);
	o += ", ";
	key(o, "exits");
	o += "[";
	for (size_t i = 0; i < n.exits.size(); i++)
	{
		const auto& e = n.exits[i];
		o += i ? ", {" : "{";
		key(o, "bearing");
		num(o, e.bearing);
		o += ", ";
		key(o, "explored");
		boolean(o, e.explored);
		o += ", ";
		key(o, "edge");
		num(o, e.edge);
		o += "}";
	}
	o += "]";
	if (n.hasTruth)
	{
		o += ", ";
		key(o, "truth");
		pose(o, n.truthPose);
	}
	if (n.openSpace >= 0)
	{
		o += ", ";
		key(o, "open_space");
		num(o, n.openSpace);
	}
	o += "}";
}

// Polygon in the anchor's frame, written in the map frame.
void polygon(
    std::string& o, const std::vector<mrpt::math::TPoint2D>& poly,
    const mrpt::poses::CPose2D& anchorInMap)
{
	o += "[";
	for (size_t i = 0; i < poly.size(); i++)
	{
		double x, y;
		anchorInMap.composePoint(poly[i].x, poly[i].y, x, y);
		o += i ? ", [" : "[";
		num(o, x);
		o += ", ";
		num(o, y);
		o += "]";
	}
	o += "]";
}

void openSpace(
    std::string& o, const gvg::TOpenSpace& s, const gvg::TGvgGraph& g)
{
	const mrpt::poses::CPose2D anchor(g.nodes.at(s.anchor).mapPose);
	o += "{";
	key(o, "id");
	num(o, s.id);
	o += ", ";
	key(o, "nodes");
	o += "[";
	for (size_t i = 0; i < s.nodes.size(); i++)
	{
		o += i ? ", " : "";
		num(o, s.nodes[i]);
	}
	o += "], ";
	key(o, "area_m2");
	num(o, s.area);
	o += ", ";
	key(o, "outline");
	polygon(o, s.outline, anchor);
	o += ", ";
	key(o, "holes");
	o += "[";
	for (size_t i = 0; i < s.holes.size(); i++)
	{
		o += i ? ", " : "";
		polygon(o, s.holes[i], anchor);
	}
	o += "]}";
}

void edge(std::string& o, const gvg::TGvgEdge& e)
{
	o += "{";
	key(o, "id");
	num(o, e.id);
	o += ", ";
	key(o, "from");
	num(o, e.from);
	o += ", ";
	key(o, "to");
	num(o, e.to);
	o += ", ";
	key(o, "length");
	num(o, e.length);
	o += ", ";
	key(o, "revisit");
	boolean(o, e.revisit);
	o += ", ";
	key(o, "width_mean");
	// No profile: NaN, written as null.
	num(o, e.widthProfile.empty()
	           ? std::nan("")
	           : std::accumulate(
	                 e.widthProfile.begin(), e.widthProfile.end(), 0.0) /
	                 static_cast<double>(e.widthProfile.size()));
	o += ", ";
	key(o, "polyline");
	o += "[";
	for (size_t i = 0; i < e.polyline.size(); i++)
	{
		o += i ? ", [" : "[";
		num(o, e.polyline[i].x);
		o += ", ";
		num(o, e.polyline[i].y);
		o += "]";
	}
	o += "], ";
	key(o, "rel_pose");
	o += "{";
	key(o, "x");
	num(o, e.relPose.mean.x());
	o += ", ";
	key(o, "y");
	num(o, e.relPose.mean.y());
	o += ", ";
	key(o, "yaw");
	num(o, e.relPose.mean.phi());
	o += ", ";
	key(o, "cov");
	o += "[";
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
		{
			if (r || c)
				o += ", ";
			num(o, e.relPose.cov(r, c));
		}
	o += "]}}";
}
}  // namespace

std::string mapToJson(const gvg::TGvgGraph& g)
{
	std::string o = "{\n  \"nodes\": [";
	for (size_t i = 0; i < g.nodes.size(); i++)
	{
		o += i ? ",\n    " : "\n    ";
		node(o, g.nodes[i]);
	}
	o += g.nodes.empty() ? "],\n  \"edges\": [" : "\n  ],\n  \"edges\": [";
	for (size_t i = 0; i < g.edges.size(); i++)
	{
		o += i ? ",\n    " : "\n    ";
		edge(o, g.edges[i]);
	}
	o += g.edges.empty() ? "],\n  \"open_spaces\": ["
	                     : "\n  ],\n  \"open_spaces\": [";
	for (size_t i = 0; i < g.openSpaces.size(); i++)
	{
		o += i ? ",\n    " : "\n    ";
		openSpace(o, g.openSpaces[i], g);
	}
	o += g.openSpaces.empty() ? "]\n}\n" : "\n  ]\n}\n";
	return o;
}

void writeMapJson(const gvg::TGvgGraph& g, const std::string& path)
{
	const std::string text = mapToJson(g);
	internal::writeTextFileAtomically(
	    path, [&](std::ostream& f) { f << text; });
}

}  // namespace gvgmap::topo
