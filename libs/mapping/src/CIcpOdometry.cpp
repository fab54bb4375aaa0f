#include <gvgmap/mapping/CIcpOdometry.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/slam/CICP.h>

#include <cmath>

namespace gvgmap::mapping
{
void CIcpOdometry::TOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(mode, string, c, s);
	ASSERTMSG_(
	    mode == "auto" || mode == "on" || mode == "off",
	    "[icp_odometry] mode must be auto, on or off");
	MRPT_LOAD_CONFIG_VAR(min_goodness, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_correction, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_correction_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_iterations, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(points_decimation, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(threshold_dist, double, c, s);
	MRPT_LOAD_CONFIG_VAR(threshold_ang_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_translation, double, c, s);
	MRPT_LOAD_CONFIG_VAR(correct_translation, bool, c, s);
	ASSERT_GE_(min_goodness, 0.0);
	ASSERT_LE_(min_goodness, 1.0);
	ASSERT_GT_(threshold_dist, 0.0);
	ASSERT_GE_(points_decimation, 1U);
}

void CIcpOdometry::TOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    mode,
	    "scan-matching odometry: auto (off when the input has true poses), on, "
	    "off");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_goodness, "[0,1] accept ICP matches above this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_correction, "[m] reject larger corrections");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_correction_deg, "[deg] reject larger heading corrections");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_iterations, "ICP iterations");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    points_decimation, "pair every n-th point of the scan");
	MRPT_SAVE_CONFIG_VAR_COMMENT(threshold_dist, "[m] ICP pairing distance");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    threshold_ang_deg,
	    "[deg] the pairing distance grows by this angle times the range");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_translation,
	    "[m] the reference scan is renewed after this much motion (0: every "
	    "scan); in between, scans are matched against it");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    correct_translation,
	    "also correct the translation (false: heading only; ICP slides "
	    "along corridors)");
}

mrpt::poses::CPose2D CIcpOdometry::correct(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& inc)
{
	if (!m_enabled)
		return inc;
	m_sincePrev = m_sincePrev + inc;
	if (m_prev && m_sincePrev.norm() < m_opts.min_translation)
		return inc;  // the reference stays: match later, farther from it
	mrpt::maps::CSimplePointsMap cur;
	cur.insertObservation(scan);
	mrpt::poses::CPose2D out = inc;
	if (m_prev && m_prev->size() > 10 && cur.size() > 10)
	{
		mrpt::slam::CICP icp;
		icp.options.maxIterations = m_opts.max_iterations;
		icp.options.thresholdDist = m_opts.threshold_dist;
		icp.options.thresholdAng = m_opts.threshold_ang_deg * M_PI / 180;
		icp.options.corresponding_points_decimation = m_opts.points_decimation;
		mrpt::slam::CICP::TReturnInfo info;
		const auto pdf = icp.Align(&*m_prev, &cur, m_sincePrev, info);
		const mrpt::poses::CPose2D est = pdf->getMeanVal();
		const mrpt::poses::CPose2D d = est - m_sincePrev;
		if (info.goodness >= m_opts.min_goodness &&
		    d.norm() <= m_opts.max_correction &&
		    std::abs(d.phi()) <= m_opts.max_correction_deg * M_PI / 180)
		{
			// The correction since the reference, applied to this step.
			const double dPhi =
			    mrpt::math::wrapToPi(est.phi() - m_sincePrev.phi());
			out =
			    m_opts.correct_translation
			        ? (mrpt::poses::CPose2D() -
			           (m_sincePrev + (mrpt::poses::CPose2D() - inc))) +
			              est
			        : mrpt::poses::CPose2D(inc.x(), inc.y(), inc.phi() + dPhi);
			m_accepted++;
		}
		else
			m_rejected++;
	}
	m_prev = std::move(cur);
	m_sincePrev = mrpt::poses::CPose2D();
	return out;
}

}  // namespace gvgmap::mapping
