#include <gvgmap/laser/events.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>

namespace gvgmap::laser
{
void TEventOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(line_dist_tol, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(angle_tol_deg, double, angle_tol, c, s);
	MRPT_LOAD_CONFIG_VAR(lookahead_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(discontinuity_min_gap_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_segment_length_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(infer_end_from_see_through, bool, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    see_through_bearing_tol_deg, double, see_through_bearing_tol, c, s);
	MRPT_LOAD_CONFIG_VAR(see_through_min_jump_m, double, c, s);

	ASSERT_GT_(line_dist_tol, 0.0);
	ASSERT_GT_(angle_tol, 0.0);
	ASSERT_LT_(angle_tol, M_PI / 2);
	ASSERT_GT_(lookahead_m, 0.0);
	ASSERT_GT_(discontinuity_min_gap_m, 0.0);
	ASSERT_GE_(min_segment_length_m, 0.0);
	ASSERT_GT_(see_through_bearing_tol, 0.0);
	ASSERT_GE_(see_through_min_jump_m, 0.0);
}

void TEventOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    line_dist_tol, "Max distance of a segment end point to the wall [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "angle_tol_deg", angle_tol,
	    "Max angle segment/corridor for a wall piece [deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(lookahead_m, "Events looked for up to [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    discontinuity_min_gap_m, "Minimum gap for a discontinuity [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_segment_length_m, "Shorter wall pieces are ignored [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    infer_end_from_see_through,
	    "Open far end + laser seen past it = End [bool]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "see_through_bearing_tol_deg", see_through_bearing_tol,
	    "Bearing tolerance of the see-through test [deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    see_through_min_jump_m, "Range jump of the see-through test [m]");
}

std::vector<size_t> collinearWallSegments(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& corridor,
    int side, double lineDistTol, double angleTol, double minSegmentLength)
{
	std::vector<size_t> out;
	if (!corridor.valid)
		return out;
	const TCorridorFrame F(corridor);
	const double tw = F.wallLateral(side);
	const int forced = side > 0 ? corridor.wall1 : corridor.wall2;
	const double cosTol = std::cos(angleTol);

	std::vector<std::pair<double, size_t>> keyed;
	for (size_t i = 0; i < segs.size(); i++)
	{
		const auto& sg = segs[i];
		if (static_cast<int>(i) != forced)
		{
			if (sg.length() < minSegmentLength)
				continue;
			const auto d = sg.direction();
			if (std::abs(d.x * F.u.x + d.y * F.u.y) < cosTol)
				continue;
			if (std::abs(F.lateral(sg.p0) - tw) > lineDistTol ||
			    std::abs(F.lateral(sg.p1) - tw) > lineDistTol)
				continue;
		}
		keyed.emplace_back(std::min(F.along(sg.p0), F.along(sg.p1)), i);
	}
	std::sort(keyed.begin(), keyed.end());
	for (const auto& k : keyed)
		out.push_back(k.second);
	return out;
}

namespace
{
struct TInterval
{
	double a = 0, b = 0;                     //!< along extent, a <= b
	mrpt::math::TPoint2D pa, pb;             //!< near and far end points
	TEndpointType tb = TEndpointType::Open;  //!< type of the far end
	size_t seg = 0;
};

/** Did the laser see past `p` (same bearing, much farther)? */
bool seenThrough(
    const std::vector<TLineSegment>& segs, size_t self,
    const mrpt::math::TPoint2D& p, const TEventOptions& opt)
{
	const double beta = std::atan2(p.y, p.x), r = p.norm();
	for (size_t j = 0; j < segs.size(); j++)
	{
		if (j == self)
			continue;
		for (const auto& q : {segs[j].p0, segs[j].p1})
		{
			if (std::abs(mrpt::math::wrapToPi(std::atan2(q.y, q.x) - beta)) <=
			        opt.see_through_bearing_tol &&
			    q.norm() >= r + opt.see_through_min_jump_m)
				return true;
		}
	}
	return false;
}
}  // namespace

std::vector<TWallEvent> detectWallEvents(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& corridor,
    const TEventOptions& opt)
{
	std::vector<TWallEvent> events;
	if (!corridor.valid)
		return events;
	const TCorridorFrame F(corridor);

	for (const int side : {+1, -1})
	{
		std::vector<TInterval> ivs;
		for (const size_t i : collinearWallSegments(
		         segs, corridor, side, opt.line_dist_tol, opt.angle_tol,
		         opt.min_segment_length_m))
		{
			const auto& sg = segs[i];
			TInterval iv;
			const double s0 = F.along(sg.p0), s1 = F.along(sg.p1);
			if (s0 <= s1)
				iv = {s0, s1, sg.p0, sg.p1, sg.end1, i};
			else
				iv = {s1, s0, sg.p1, sg.p0, sg.end0, i};
			if (iv.a > opt.lookahead_m)
				continue;
			ivs.push_back(iv);
		}
		if (ivs.empty())
			continue;
		std::sort(
		    ivs.begin(), ivs.end(),
		    [](const TInterval& x, const TInterval& y) { return x.a < y.a; });

		TInterval reach = ivs.front();
		for (size_t k = 1; k < ivs.size(); k++)
		{
			const auto& iv = ivs[k];
			const double gap = iv.a - reach.b;
			if (gap > opt.discontinuity_min_gap_m && iv.a > 0)
			{
				TWallEvent ev;
				ev.kind = TWallEventKind::Discontinuity;
				ev.side = side;
				ev.position = reach.pb;
				ev.resume = iv.pa;
				ev.gap = gap;
				ev.along = reach.b;
				events.push_back(ev);
			}
			if (iv.b > reach.b)
				reach = iv;
		}

		if (reach.b > 0 && reach.b <= opt.lookahead_m)
		{
			bool isEnd = reach.tb != TEndpointType::Open;
			if (!isEnd && opt.infer_end_from_see_through)
				isEnd = seenThrough(segs, reach.seg, reach.pb, opt);
			if (isEnd)
			{
				TWallEvent ev;
				ev.kind = TWallEventKind::End;
				ev.side = side;
				ev.position = reach.pb;
				ev.resume = reach.pb;
				ev.along = reach.b;
				events.push_back(ev);
			}
		}
	}
	return events;
}

}  // namespace gvgmap::laser
