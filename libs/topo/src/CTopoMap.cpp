#include <gvgmap/topo/CTopoMap.h>
#include <mrpt/serialization/CArchive.h>

#include <stdexcept>
#include <string>

IMPLEMENTS_SERIALIZABLE(
    CTopoMap, mrpt::serialization::CSerializable, gvgmap::topo)

namespace gvgmap::topo
{
CTopoNode& CTopoMap::addNode(const CTopoNode& n)
{
	const auto [it, inserted] = m_nodes.emplace(n.id, n);
	if (!inserted)
		throw std::invalid_argument(
		    "CTopoMap: duplicate node id " + std::to_string(n.id));
	return it->second;
}

CTopoArc& CTopoMap::addArc(const CTopoArc& a)
{
	if (!m_nodes.count(a.from) || !m_nodes.count(a.to))
		throw std::invalid_argument(
		    "CTopoMap: arc " + std::to_string(a.id) + " refers to a missing " +
		    "node (" + std::to_string(a.from) + " -> " + std::to_string(a.to) +
		    ")");
	const auto [it, inserted] = m_arcs.emplace(a.id, a);
	if (!inserted)
		throw std::invalid_argument(
		    "CTopoMap: duplicate arc id " + std::to_string(a.id));
	return it->second;
}

const CTopoNode* CTopoMap::node(uint32_t id) const
{
	const auto it = m_nodes.find(id);
	return it == m_nodes.end() ? nullptr : &it->second;
}

CTopoNode* CTopoMap::node(uint32_t id)
{
	const auto it = m_nodes.find(id);
	return it == m_nodes.end() ? nullptr : &it->second;
}

const CTopoArc* CTopoMap::arc(uint32_t id) const
{
	const auto it = m_arcs.find(id);
	return it == m_arcs.end() ? nullptr : &it->second;
}

CTopoArc* CTopoMap::arc(uint32_t id)
{
	const auto it = m_arcs.find(id);
	return it == m_arcs.end() ? nullptr : &it->second;
}

std::vector<uint32_t> CTopoMap::arcsOf(uint32_t nodeId) const
{
	std::vector<uint32_t> ids;
	for (const auto& [id, a] : m_arcs)
		if (a.from == nodeId || a.to == nodeId)
			ids.push_back(id);
	return ids;
}

void CTopoMap::clear()
{
	m_nodes.clear();
	m_arcs.clear();
}

uint8_t CTopoMap::serializeGetVersion() const
{
	return 0;
}

void CTopoMap::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << static_cast<uint32_t>(m_nodes.size());
	for (const auto& kv : m_nodes)
		out << kv.second;
	out << static_cast<uint32_t>(m_arcs.size());
	for (const auto& kv : m_arcs)
		out << kv.second;
}

void CTopoMap::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			clear();
			// Through addNode/addArc: a file with dangling arcs is refused.
			const auto nNodes = in.ReadAs<uint32_t>();
			for (uint32_t i = 0; i < nNodes; i++)
			{
				CTopoNode n;
				in >> n;
				addNode(n);
			}
			const auto nArcs = in.ReadAs<uint32_t>();
			for (uint32_t i = 0; i < nArcs; i++)
			{
				CTopoArc a;
				in >> a;
				addArc(a);
			}
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

}  // namespace gvgmap::topo
