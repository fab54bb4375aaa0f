/* gvgmap: the hybrid metric-topological map (our replacement for
 * mrpt::hmtslam, whose CHMHMapNode/CHMHMapArc cannot be built in MRPT
 * 2.5.8). Nodes are places with a map-frame pose, arcs carry the relative
 * pose PDF between their end nodes; both carry typed annotations (see
 * annotations.h). The GVG of Hayet et al. maps onto it one to one:
 * meet-points -> nodes + CAnnotationMeetPoint, GVG edges -> arcs +
 * CAnnotationGvgPath. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/topo/CTopoArc.h>
#include <gvgmap/topo/CTopoNode.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gvgmap::topo
{
class CTopoMap : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CTopoMap, gvgmap::topo)
public:
	/** Conventional file name of a saved map. */
	static constexpr const char* kDefaultFileName = "map.gvgmap";

	/** \exception std::invalid_argument if the id is already used. */
	CTopoNode& addNode(const CTopoNode& n);
	/** \exception std::invalid_argument if the id is already used or an end
	 * node is missing. */
	CTopoArc& addArc(const CTopoArc& a);

	const CTopoNode* node(uint32_t id) const;
	CTopoNode* node(uint32_t id);
	const CTopoArc* arc(uint32_t id) const;
	CTopoArc* arc(uint32_t id);
	/** Ids of the arcs leaving or entering a node, ascending. */
	std::vector<uint32_t> arcsOf(uint32_t nodeId) const;

	/** By id, ascending. */
	const std::map<uint32_t, CTopoNode>& nodes() const { return m_nodes; }
	const std::map<uint32_t, CTopoArc>& arcs() const { return m_arcs; }
	void clear();

	/** Node pose = mapPose; everything else of TGvgGraph goes into the
	 * annotations, so that toGraph() gives the same graph back. */
	static CTopoMap fromGraph(const gvg::TGvgGraph& g);
	/** Inverse of fromGraph(). Without a CAnnotationMeetPoint the odometry
	 * pose is the map pose and the type Unknown; without a
	 * CAnnotationGvgPath the length is the straight-line distance.
	 * \exception std::runtime_error if node or arc ids are not 0..N-1. */
	gvg::TGvgGraph toGraph() const;

	/** Writes a gz-compressed archive to path+".tmp", then renames it onto
	 * path, so that a crash never leaves a half-written map.
	 * \exception std::runtime_error naming the file on failure. */
	void saveToFile(const std::string& path) const;
	/** Replaces this map by the one in the file; unchanged on failure.
	 * \exception std::runtime_error with a one-line message naming the file. */
	void loadFromFile(const std::string& path);

private:
	std::map<uint32_t, CTopoNode> m_nodes;
	std::map<uint32_t, CTopoArc> m_arcs;
};

}  // namespace gvgmap::topo
