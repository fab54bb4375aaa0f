#include <gvgmap/gvg/junctionMatching.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace gvgmap::gvg
{
TMatchStats matchPoints(
    const std::vector<mrpt::math::TPoint2D>& detected,
    const std::vector<mrpt::math::TPoint2D>& reference, double radius)
{
	ASSERT_(radius >= 0);
	struct TPair
	{
		double d;
		int det, ref;
	};
	std::vector<TPair> pairs;
	for (size_t i = 0; i < detected.size(); i++)
		for (size_t j = 0; j < reference.size(); j++)
		{
			const double d = std::hypot(
			    detected[i].x - reference[j].x, detected[i].y - reference[j].y);
			if (d <= radius)
				pairs.push_back({d, static_cast<int>(i), static_cast<int>(j)});
		}
	std::sort(
	    pairs.begin(), pairs.end(),
	    [](const TPair& a, const TPair& b)
	    { return std::tie(a.d, a.det, a.ref) < std::tie(b.d, b.det, b.ref); });

	TMatchStats s;
	std::vector<bool> usedDet(detected.size(), false);
	std::vector<bool> usedRef(reference.size(), false);
	std::vector<double> errors;
	for (const auto& p : pairs)
	{
		if (usedDet[p.det] || usedRef[p.ref])
			continue;
		usedDet[p.det] = usedRef[p.ref] = true;
		s.matches.emplace_back(p.det, p.ref);
		errors.push_back(p.d);
	}
	s.true_positives = s.matches.size();
	s.false_positives = detected.size() - s.true_positives;
	s.false_negatives = reference.size() - s.true_positives;
	if (!detected.empty())
		s.precision = static_cast<double>(s.true_positives) / detected.size();
	if (!reference.empty())
		s.recall = static_cast<double>(s.true_positives) / reference.size();
	s.f1 = s.precision + s.recall > 0
	           ? 2 * s.precision * s.recall / (s.precision + s.recall)
	           : 0.0;
	if (!errors.empty())
	{
		// errors are already sorted (pairs were accepted by distance).
		const size_t n = errors.size();
		s.median_error =
		    n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
		s.max_error = errors.back();
		double sum = 0;
		for (double e : errors)
			sum += e;
		s.mean_error = sum / n;
	}
	return s;
}

}  // namespace gvgmap::gvg
