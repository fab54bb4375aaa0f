/* JSON export of a GVG map, written by hand (no JSON dependency). */
#include <gvgmap/topo/exporters.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include <gvgmap/topo/textIo.h>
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
	o += "}";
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
	o += g.edges.empty() ? "]\n}\n" : "\n  ]\n}\n";
	return o;
}

void writeMapJson(const gvg::TGvgGraph& g, const std::string& path)
{
	const std::string text = mapToJson(g);
	internal::writeTextFileAtomically(
	    path, [&](std::ostream& f) { f << text; });
}

}  // namespace gvgmap::topo
