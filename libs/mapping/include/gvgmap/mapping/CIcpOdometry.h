/* gvgmap: scan-matching correction of wheel odometry (MRPT's CICP,
 * scan to reference scan with the odometry since it as the initial guess;
 * the reference is renewed after min_translation of motion). Wheel
 * slip makes the heading drift; re-visit recognition needs a small drift to
 * keep its gate small in a dense network of junctions. Falls back to the
 * raw increment when the match is poor (goodness below min_goodness).
 * By default only the heading is corrected: in a corridor, scan matching
 * cannot see the motion along the walls (every point slides on its wall)
 * and its translation loses the robot's progress (measured on simulated
 * corridors: a T junction placed 4 m short after 8 m of travel). */
#pragma once

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <optional>

namespace gvgmap::mapping
{
class CIcpOdometry
{
public:
	struct TOptions : public mrpt::config::CLoadableOptions
	{
		/** "auto": on unless the input carries corrected (true) poses, whose
		 * odometry needs no correction (CARMEN corrected logs); "on"; "off" */
		std::string mode = "auto";
		double min_goodness = 0.6;       //!< [0,1] accept matches above (0.6)
		double max_correction = 0.5;     //!< [m] larger corrections rejected
		double max_correction_deg = 10;  //!< [deg] idem for the heading
		/** ICP iterations (200). With MRPT's 40 and every 5th point
		 * paired, the heading of a match erred by +0.084 deg on average
		 * (sd 0.43) on a simulated exploration of Freiburg 079 (1019
		 * matches): 85 deg over the run; with 200 and every point, +0.039
		 * (sd 0.23). */
		uint32_t max_iterations = 200;
		/** Pair every n-th point of the scan (1; MRPT's default is 5) */
		uint32_t points_decimation = 1;
		double threshold_dist = 0.4;  //!< [m] ICP pairing distance (0.4)
		/** [deg] the pairing distance grows by this angle times the range
		 * (0). MRPT's 2 deg pairs points 0.28 m farther apart at 8 m: on
		 * the simulated Freiburg 079 recording the heading of a match erred
		 * by +0.039 deg (sd 0.23) with it, +0.024 (sd 0.18) without. */
		double threshold_ang_deg = 0;
		/** [m] the scan matched against is kept until the odometry has
		 * moved this far from it (0: the previous scan): each match errs
		 * by a fraction of a degree, and a fast laser turning in place
		 * adds those errors up at every scan */
		double min_translation = 0.3;
		/** Also take the translation from ICP (false: heading only) */
		bool correct_translation = false;

		void loadFromConfigFile(
		    const mrpt::config::CConfigFileBase& c,
		    const std::string& section) override;
		void saveToConfigFile(
		    mrpt::config::CConfigFileBase& c,
		    const std::string& section) const override;
	};

	/** inputHasTruth: the input gives corrected poses (see mode "auto"). */
	CIcpOdometry(const TOptions& o, bool inputHasTruth)
	    : m_opts(o),
	      m_enabled(o.mode == "on" || (o.mode == "auto" && !inputHasTruth))
	{
	}
	bool enabled() const { return m_enabled; }

	/** Corrected robot motion since the previous scan (previous robot
	 * frame), given the odometry's. The first scan returns `odometryIncrement`.
	 */
	mrpt::poses::CPose2D correct(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::poses::CPose2D& odometryIncrement);
	void reset()
	{
		m_prev.reset();
		m_sincePrev = mrpt::poses::CPose2D();
	}
	size_t accepted() const { return m_accepted; }
	size_t rejected() const { return m_rejected; }

private:
	TOptions m_opts;
	bool m_enabled;
	std::optional<mrpt::maps::CSimplePointsMap> m_prev;  //!< matched against
	mrpt::poses::CPose2D m_sincePrev;  //!< odometry since m_prev, corrected
	size_t m_accepted = 0, m_rejected = 0;
};

}  // namespace gvgmap::mapping
