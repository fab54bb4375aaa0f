/* CTopoMap <-> gvg::TGvgGraph conversion. */
#include <gvgmap/topo/CTopoMap.h>
#include <mrpt/poses/CPose2D.h>

#include <stdexcept>
#include <string>

namespace gvgmap::topo
{
namespace
{
// Polygons from the frame `from` into the frame `to` (odometry poses).
std::vector<mrpt::math::TPoint2D> reframe(
    const std::vector<mrpt::math::TPoint2D>& poly,
    const mrpt::math::TPose2D& from, const mrpt::math::TPose2D& to)
{
	const mrpt::poses::CPose2D rel =
	    mrpt::poses::CPose2D(from) - mrpt::poses::CPose2D(to);
	std::vector<mrpt::math::TPoint2D> out(poly.size());
	for (size_t i = 0; i < poly.size(); i++)
		rel.composePoint(poly[i].x, poly[i].y, out[i].x, out[i].y);
	return out;
}

CAnnotationOpenSpace::Ptr openSpaceAnnotation(
    const gvg::TGvgGraph& g, const gvg::TMeetPoint& mp)
{
	const auto& os = g.openSpaces.at(mp.openSpace);
	const auto& anchor = g.nodes.at(os.anchor).pose;
	auto a = CAnnotationOpenSpace::Create();
	a->openSpaceId = os.id;
	a->area = os.area;
	a->outline = reframe(os.outline, anchor, mp.pose);
	for (const auto& h : os.holes)
		a->holes.push_back(reframe(h, anchor, mp.pose));
	return a;
}
}  // namespace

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
		if (mp.openSpace >= 0)
			n.setAnnotation(openSpaceAnnotation(g, mp));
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
		if (const auto a = n.getAnnotation<CAnnotationOpenSpace>(); a)
		{
			mp.openSpace = static_cast<int32_t>(a->openSpaceId);
			if (g.openSpaces.size() <= a->openSpaceId)
				g.openSpaces.resize(a->openSpaceId + 1);
			auto& os = g.openSpaces[a->openSpaceId];
			os.id = a->openSpaceId;
			if (os.nodes.empty())  // the first node is the anchor
			{
				os.anchor = id;
				os.area = a->area;
				os.outline = a->outline;
				os.holes = a->holes;
			}
			os.nodes.push_back(id);
		}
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
