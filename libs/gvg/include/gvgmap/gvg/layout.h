/* gvgmap: global layout of the GVG (Hayet et al. IROS 2002, section 4: the
 * map is a graph of meet-points whose relative placements come from the
 * edges; re-visits close loops and make the layout globally consistent).
 *
 * optimizeLayout() works on each connected component separately:
 *  1. the component's root is its lowest node id (with anchor_at_junction:
 *     its lowest id of degree >= 2, if any); it keeps its odometry pose
 *     (TMeetPoint::pose) as map pose, which anchors the map frame to the
 *     odometry frame and is never moved by the optimiser;
 *  2. initial guesses: breadth-first composition of the edges' relPose means
 *     from the root, over odometry edges first and then over revisit edges
 *     for nodes only reachable through them;
 *  3. if the component has loops, sparse pose adjustment
 *     (mrpt::graphslam::optimize_graph_spa_levmarq, Konolige et al. 2010)
 *     over all its edges, weighted by the inverse edge covariances;
 *  4. the result is written to TMeetPoint::mapPose.
 * Trees keep the composed poses exactly; self-loop edges carry no
 * information on relative placement and are ignored. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/poses/CPosePDFGaussianInf.h>

namespace gvgmap::gvg
{
struct TLayoutOptions : public mrpt::config::CLoadableOptions
{
	int max_iterations = 100;  //!< Levenberg-Marquardt iterations (default 100)
	/** [m] > 0: every node is also held, this loosely, where the robot
	 * placed it (TMeetPoint::pose): for a robot that re-localises on-line
	 * (gvgmap-explore) or corrected input poses, better than the edges
	 * alone; <= 0: off */
	double prior_sigma = 0;
	double prior_sigma_deg = 1;  //!< [deg] the same for its heading
	/** Rounds of reweighting: an edge whose squared Mahalanobis residual
	 * exceeds robust_chi2 has its information scaled by robust_chi2 / chi2
	 * and the layout is solved again; 0 = plain least squares */
	int robust_rounds = 0;
	double robust_chi2 = 9;
	/** Anchor each component at its lowest id of degree >= 2 (a junction
	 * or a bend) rather than its lowest id: a dead end's position swings
	 * with the view, a poor anchor (gvgmap-build: true) */
	bool anchor_at_junction = false;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c, const std::string& s) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c, const std::string& s) const override;
};

/** Computes every node's mapPose from the edges (see the steps above).
 * \exception std::invalid_argument if an edge refers to a missing node or a
 * node's id differs from its index. */
void optimizeLayout(TGvgGraph& g, const TLayoutOptions& opts = {});

/** Information form of an edge covariance. Eigenvalues of the covariance
 * below kMinVariance are raised to it, so that a covariance left at zero or
 * singular gives a finite but stiff constraint.
 * \exception std::invalid_argument on a non-finite covariance. */
mrpt::poses::CPosePDFGaussianInf toInformationForm(
    const mrpt::poses::CPosePDFGaussian& p);
constexpr double kMinVariance = 1e-6;  //!< [m^2] and [rad^2]

/** The graph as MRPT pose graph: nodes at mapPose (root = node 0), one edge
 * per TGvgEdge (relPose in information form), self-loops included. */
mrpt::graphs::CNetworkOfPoses2DInf toPoseGraph(const TGvgGraph& g);

}  // namespace gvgmap::gvg
