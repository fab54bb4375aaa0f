/* gvgmap: one-to-one matching of detected meet-points against reference
 * junctions (evaluation of Hayet et al. IROS 2002, section 2 meet-points
 * against the grid Voronoi baseline, see gridVoronoi.h).
 *
 * Matching is greedy by increasing distance: all (detected, reference)
 * pairs closer than the radius are sorted by distance (ties: lower detected
 * index, then lower reference index) and a pair is accepted when neither
 * point is matched yet. For the sparse junction sets of indoor maps this
 * equals the optimal assignment except in rare chains of near-equal
 * distances, and it never matches a point beyond the radius.
 */
#pragma once

#include <mrpt/math/TPoint2D.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace gvgmap::gvg
{
struct TMatchStats
{
	size_t true_positives = 0;   //!< matched pairs
	size_t false_positives = 0;  //!< unmatched detected points
	size_t false_negatives = 0;  //!< unmatched reference points
	/** TP / detected; 1.0 when nothing was detected (no false detection). */
	double precision = 1.0;
	/** TP / reference; 1.0 when the reference is empty. */
	double recall = 1.0;
	/** Harmonic mean of precision and recall (0 when both are 0). */
	double f1 = 1.0;
	double median_error = 0;  //!< of the matched distances [m], 0 if none
	double max_error = 0;     //!< [m], 0 if none
	double mean_error = 0;    //!< [m], 0 if none
	/** (detected index, reference index), by increasing distance. */
	std::vector<std::pair<int, int>> matches;
};

/** Greedy one-to-one matching within `radius` [m] (see above). */
TMatchStats matchPoints(
    const std::vector<mrpt::math::TPoint2D>& detected,
    const std::vector<mrpt::math::TPoint2D>& reference, double radius);

}  // namespace gvgmap::gvg
