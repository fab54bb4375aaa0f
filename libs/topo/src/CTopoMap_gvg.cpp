/* CTopoMap <-> gvg::TGvgGraph conversion. */
#include <gvgmap/topo/CTopoMap.h>

#include <stdexcept>
#include <string>

namespace gvgmap::topo
{
CTopoMap CTopoMap::fromGraph(const gvg::TGvgGraph& g)
{
	CTopoMap m;
	for (const auto& mp : g.nodes)
	{
		CTopoNode n(
		    mp.id,
		    std::string(laser::toString(mp.type)) + "#" + std::to_string(mp.id),
		    mp.mapPose);
		auto a = CAnnotationMeetPoint::Create();
		a->type = mp.type;
		a->degree = mp.degree;
		a->odomPose = mp.pose;
		a->clearance = mp.clearance;
		a->exits = mp.exits;
		a->observations = mp.observations;
		a->visits = mp.visits;
		a->firstSeen = mp.firstSeen;
		a->truthPose = mp.truthPose;
		a->hasTruth = mp.hasTruth;
		n.setAnnotation(a);
		m.addNode(n);
	}
	for (const auto& e : g.edges)
	{
		CTopoArc arc(e.id, e.from, e.to, e.relPose);
		auto a = CAnnotationGvgPath::Create();
		a->length = e.length;
		a->widthProfile = e.widthProfile;
		a->polyline = e.polyline;
		a->revisit = e.revisit;
		arc.setAnnotation(a);
		m.addArc(arc);
	}
	return m;
}

gvg::TGvgGraph CTopoMap::toGraph() const
{
	gvg::TGvgGraph g;
	// TGvgGraph indexes by id: ids must be dense from 0 (maps are sorted).
	uint32_t expected = 0;
	for (const auto& [id, n] : m_nodes)
	{
		if (id != expected++)
			throw std::runtime_error(
			    "CTopoMap::toGraph: node ids are not 0..N-1 (missing " +
			    std::to_string(expected - 1) + ")");
		gvg::TMeetPoint mp;
		mp.id = id;
		mp.mapPose = n.pose;
		if (const auto a = n.getAnnotation<CAnnotationMeetPoint>(); a)
		{
			mp.type = a->type;
			mp.degree = a->degree;
			mp.pose = a->odomPose;
			mp.clearance = a->clearance;
			mp.exits = a->exits;
			mp.observations = a->observations;
			mp.visits = a->visits;
			mp.firstSeen = a->firstSeen;
			mp.truthPose = a->truthPose;
			mp.hasTruth = a->hasTruth;
		}
		else
			mp.pose = n.pose;
		g.nodes.push_back(std::move(mp));
	}
	expected = 0;
	for (const auto& [id, arc] : m_arcs)
	{
		if (id != expected++)
			throw std::runtime_error(
			    "CTopoMap::toGraph: arc ids are not 0..N-1 (missing " +
			    std::to_string(expected - 1) + ")");
		gvg::TGvgEdge e;
		e.id = id;
		e.from = arc.from;
		e.to = arc.to;
		e.relPose = arc.relPose;
		if (const auto a = arc.getAnnotation<CAnnotationGvgPath>(); a)
		{
			e.length = a->length;
			e.widthProfile = a->widthProfile;
			e.polyline = a->polyline;
			e.revisit = a->revisit;
		}
		else
			e.length = arc.relPose.mean.norm();
		g.edges.push_back(std::move(e));
	}
	return g;
}

}  // namespace gvgmap::topo
