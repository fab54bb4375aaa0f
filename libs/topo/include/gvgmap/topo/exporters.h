/* gvgmap: text exports of a GVG map for other tools. Both writers go
 * through path+".tmp" and a rename, so readers never see half a file. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>

#include <string>

namespace gvgmap::topo
{
/** The map as JSON: {"nodes": [...], "edges": [...], "open_spaces": [...]}.
 * Nodes: id, type, degree, pose (map frame), odom_pose, clearance,
 * observations, visits, first_seen, exits [{bearing, explored, edge}],
 * truth when known, open_space (its id) when in one.
 * Edges: id, from, to, length, revisit, width_mean, polyline [[x,y],...]
 * (from-node frame), rel_pose {x, y, yaw, cov: 9 numbers row-major}.
 * Open spaces: id, nodes [ids], area_m2, outline [[x,y],...] (map frame,
 * counter-clockwise), holes [[[x,y],...], ...] (map frame).
 * Angles in radians, lengths in metres; non-finite numbers become null. */
std::string mapToJson(const gvg::TGvgGraph& g);
/** mapToJson() written atomically. \exception std::runtime_error */
void writeMapJson(const gvg::TGvgGraph& g, const std::string& path);

/** The map as an MRPT/g2o pose graph (VERTEX_SE2 at mapPose, EDGE_SE2 with
 * the information matrix of relPose, FIX on node 0), viewable with
 * `graph-slam --view -i map.graph`. Self-loop edges are not written (the
 * format has no use for them). \exception std::runtime_error */
void writeMapGraph(const gvg::TGvgGraph& g, const std::string& path);

}  // namespace gvgmap::topo
