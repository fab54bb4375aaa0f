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
	MRPT_LOAD_CONFIG_VAR(prior_sigma, double, c, s);
	MRPT_LOAD_CONFIG_VAR(prior_sigma_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(robust_rounds, int, c, s);
	MRPT_LOAD_CONFIG_VAR(robust_chi2, double, c, s);
	MRPT_LOAD_CONFIG_VAR(anchor_at_junction, bool, c, s);
	ASSERT_GT_(prior_sigma_deg, 0.0);
	ASSERT_GT_(robust_chi2, 0.0);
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
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    prior_sigma,
	    "[m] each node held where the robot placed it, this loosely (0: off; "
	    "gvgmap-build: -1 = 0.3 for corrected input poses, else off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(prior_sigma_deg, "[deg] and its heading");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    robust_rounds,
	    "reweighting rounds for edges off the consensus (0: none)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    robust_chi2,
	    "squared Mahalanobis residual beyond which an edge is downweighted");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    anchor_at_junction,
	    "anchor each part of the map at its first node of degree >= 2, not "
	    "at its first node (a dead end is a poor anchor)");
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
	for (uint32_t first = 0; first < N; first++)
	{
		if (placed[first])
			continue;
		// Ascending scan: the first unplaced id is its component's lowest.
		uint32_t root = first;
		std::vector<uint32_t> comp;
		for (int pass = 0; pass < 2; pass++)
		{
			guess[root] = mrpt::poses::CPose2D(g.nodes[root].pose);
			placed[root] = true;
			comp = {root};
			composeBfs(g, inc, false, {root}, guess, placed, comp);
			composeBfs(
			    g, inc, true, std::deque<uint32_t>(comp.begin(), comp.end()),
			    guess, placed, comp);
			if (!opts.anchor_at_junction || g.nodes[root].degree >= 2)
				break;
			uint32_t junction = root;
			for (const uint32_t n : comp)
				if (g.nodes[n].degree >= 2 &&
				    (junction == root || n < junction))
					junction = n;
			if (junction == root)
				break;
			for (const uint32_t n : comp)
				placed[n] = false;
			root = junction;
		}

		size_t numEdges = 0;
		for (const uint32_t n : comp)
			for (const auto& in : inc[n])
				if (in.forward)
					numEdges++;

		const bool priors = opts.prior_sigma > 0 && comp.size() > 1;
		if (numEdges >= comp.size() || priors)  // loops, or priors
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
			if (priors)
			{
				// Each node where the robot placed it (its pose, corrected
				// on-line), loosely: against the root, which stays put.
				mrpt::poses::CPosePDFGaussianInf prior;
				prior.cov_inv.setZero();
				prior.cov_inv(0, 0) = prior.cov_inv(1, 1) =
				    1.0 / (opts.prior_sigma * opts.prior_sigma);
				prior.cov_inv(2, 2) =
				    1.0 / std::pow(mrpt::DEG2RAD(opts.prior_sigma_deg), 2);
				const mrpt::poses::CPose2D rootPose(g.nodes[root].pose);
				for (const uint32_t n : comp)
					if (n != root)
					{
						prior.mean =
						    mrpt::poses::CPose2D(g.nodes[n].pose) - rootPose;
						pg.insertEdge(root, n, prior);
					}
			}
			mrpt::containers::yaml params = mrpt::containers::yaml::Map();
			params["max_iterations"] =
			    static_cast<uint64_t>(std::max(1, opts.max_iterations));
			mrpt::graphslam::TResultInfoSpaLevMarq info;
			mrpt::graphslam::optimize_graph_spa_levmarq(
			    pg, info, nullptr, params);
			// Iteratively reweighted: an edge far off the others' consensus
			// (two nodes joined by a zero-length edge a metre apart) is
			// downweighted (Huber-like) instead of bending the layout.
			for (int round = 0; round < opts.robust_rounds; round++)
			{
				bool changed = false;
				for (auto& [ft, edge] : pg.edges)
				{
					const auto d = pg.nodes.at(ft.second) -
					               (pg.nodes.at(ft.first) + edge.mean);
					const Eigen::Vector3d r(d.x(), d.y(), d.phi());
					const double chi2 = r.dot(edge.cov_inv.asEigen() * r);
					if (chi2 > opts.robust_chi2 * 1.01)
					{
						edge.cov_inv *= opts.robust_chi2 / chi2;
						changed = true;
					}
				}
				if (!changed)
					break;
				mrpt::graphslam::optimize_graph_spa_levmarq(
				    pg, info, nullptr, params);
			}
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
