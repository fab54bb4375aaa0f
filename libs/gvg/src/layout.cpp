#include <gvgmap/gvg/layout.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/containers/yaml.h>
#include <mrpt/graphslam/levmarq.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace gvgmap::gvg
{
void TLayoutOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(max_iterations, int, c, s);
	ASSERTMSG_(
	    max_iterations >= 1, mrpt::format(
	                             "[%s] max_iterations must be >= 1, got %d",
	                             s.c_str(), max_iterations));
}

void TLayoutOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_iterations, "Levenberg-Marquardt iterations of the global layout");
}

mrpt::poses::CPosePDFGaussianInf toInformationForm(
    const mrpt::poses::CPosePDFGaussian& p)
{
	const Eigen::Matrix3d cov = p.cov.asEigen();
	if (!cov.allFinite())
		throw std::invalid_argument("toInformationForm: non-finite covariance");
	// Clamping the eigenvalues handles zero, singular and slightly
	// indefinite covariances alike.
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(
	    0.5 * (cov + cov.transpose()));
	Eigen::Vector3d invEig;
	for (int i = 0; i < 3; i++)
		invEig[i] = 1.0 / std::max(es.eigenvalues()[i], kMinVariance);
	mrpt::poses::CPosePDFGaussianInf out;
	out.mean = p.mean;
	out.cov_inv = mrpt::math::CMatrixDouble33(
	    es.eigenvectors() * invEig.asDiagonal() *
	    es.eigenvectors().transpose());
	return out;
}

namespace
{
void validate(const TGvgGraph& g)
{
	for (size_t i = 0; i < g.nodes.size(); i++)
		if (g.nodes[i].id != i)
			throw std::invalid_argument(
			    "GVG layout: node at index " + std::to_string(i) + " has id " +
			    std::to_string(g.nodes[i].id));
	for (const auto& e : g.edges)
		if (e.from >= g.nodes.size() || e.to >= g.nodes.size())
			throw std::invalid_argument(
			    "GVG layout: edge " + std::to_string(e.id) +
			    " refers to a missing node (" + std::to_string(e.from) +
			    " -> " + std::to_string(e.to) + ")");
}

struct TIncidence
{
	size_t edge;     //!< index in TGvgGraph::edges
	uint32_t other;  //!< node at the other end
	bool forward;    //!< we stand at edge.from
};

/** Breadth-first pose composition from the already placed nodes in `queue`
 * (in placement order), following only revisit edges if `useRevisits`. */
void composeBfs(
    const TGvgGraph& g, const std::vector<std::vector<TIncidence>>& inc,
    bool useRevisits, std::deque<uint32_t> queue,
    std::vector<mrpt::poses::CPose2D>& guess, std::vector<bool>& placed,
    std::vector<uint32_t>& order)
{
	while (!queue.empty())
	{
		const uint32_t cur = queue.front();
		queue.pop_front();
		for (const auto& in : inc[cur])
		{
			const auto& e = g.edges[in.edge];
			if (placed[in.other] || (e.revisit && !useRevisits))
				continue;
			if (in.forward)
				guess[in.other] = guess[cur] + e.relPose.mean;
			else
				guess[in.other] =
				    guess[cur] + (mrpt::poses::CPose2D() - e.relPose.mean);
			placed[in.other] = true;
			order.push_back(in.other);
			queue.push_back(in.other);
		}
	}
}
}  // namespace

void optimizeLayout(TGvgGraph& g, const TLayoutOptions& opts)
{
	validate(g);
	const size_t N = g.nodes.size();
	std::vector<std::vector<TIncidence>> inc(N);
	for (size_t i = 0; i < g.edges.size(); i++)
	{
		const auto& e = g.edges[i];
		if (e.from == e.to)
			continue;
		inc[e.from].push_back({i, e.to, true});
		inc[e.to].push_back({i, e.from, false});
	}

	std::vector<mrpt::poses::CPose2D> guess(N);
	std::vector<bool> placed(N, false);
	for (uint32_t root = 0; root < N; root++)
	{
		if (placed[root])
			continue;
		// Ascending scan: the first unplaced id is its component's lowest.
		guess[root] = mrpt::poses::CPose2D(g.nodes[root].pose);
		placed[root] = true;
		std::vector<uint32_t> comp = {root};
		composeBfs(g, inc, false, {root}, guess, placed, comp);
		composeBfs(
		    g, inc, true, std::deque<uint32_t>(comp.begin(), comp.end()), guess,
		    placed, comp);

		size_t numEdges = 0;
		for (const uint32_t n : comp)
			for (const auto& in : inc[n])
				if (in.forward)
					numEdges++;

		if (numEdges >= comp.size())  // has loops: not a tree
		{
			mrpt::graphs::CNetworkOfPoses2DInf pg;
			pg.root = root;
			for (const uint32_t n : comp)
			{
				pg.nodes[n] = guess[n];
				for (const auto& in : inc[n])
					if (in.forward)
					{
						const auto& e = g.edges[in.edge];
						pg.insertEdge(
						    e.from, e.to, toInformationForm(e.relPose));
					}
			}
			mrpt::containers::yaml params = mrpt::containers::yaml::Map();
			params["max_iterations"] =
			    static_cast<uint64_t>(std::max(1, opts.max_iterations));
			mrpt::graphslam::TResultInfoSpaLevMarq info;
			mrpt::graphslam::optimize_graph_spa_levmarq(
			    pg, info, nullptr, params);
			for (const uint32_t n : comp)
				guess[n] = pg.nodes.at(n);
		}
		for (const uint32_t n : comp)
			g.nodes[n].mapPose = guess[n].asTPose();
	}
}

mrpt::graphs::CNetworkOfPoses2DInf toPoseGraph(const TGvgGraph& g)
{
	validate(g);
	mrpt::graphs::CNetworkOfPoses2DInf pg;
	for (const auto& n : g.nodes)
		pg.nodes[n.id] = mrpt::poses::CPose2D(n.mapPose);
	pg.root = 0;
	for (const auto& e : g.edges)
		pg.insertEdge(e.from, e.to, toInformationForm(e.relPose));
	return pg;
}

}  // namespace gvgmap::gvg
