/* gvgmap: one simulated run. Owns the robot, its sensors and what is
 * recorded: the rawlog (as rawlog-grabber writes it, images in
 * <rawlog>_Images/), and the ground truth (true poses, world GVG,
 * landmarks, per-image visible landmarks, T_sc and intrinsics). Whoever
 * drives (gvgmap-sim's pure pursuit, later the explorer) calls step() with
 * a velocity command and reads the sensor data it returns. */
#pragma once

#include <gvgmap/sim/CLaserSimulator.h>
#include <gvgmap/sim/CSimRobot.h>
#include <gvgmap/sim/CWorldRenderer.h>
#include <gvgmap/sim/cameraRig.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace gvgmap::sim
{
struct TSimOptions : public mrpt::config::CLoadableOptions
{
	double dt = 0.01;  //!< [s] simulation step
	/** "observations" (CObservationOdometry + scans + images, one object
	 * each) or "sensory_frame" (CActionCollection with a
	 * CActionRobotMovement2D + CSensoryFrame per scan). */
	std::string rawlog_layout = "observations";
	std::string odometry_label = "ODOMETRY";
	bool camera_enabled = true;
	uint32_t seed = 1;
	TLaserSimOptions laser;
	TRobotSimOptions robot;
	TCameraRigOptions camera;
	TTrueGvgOptions gvg;

	/** Sections [simulation], [laser], [robot], [camera], [ground_truth]. */
	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** What one step produced (pointers stay valid until the next step). */
struct TSimStepData
{
	mrpt::obs::CObservation2DRangeScan::Ptr scan;   //!< null: no scan now
	mrpt::obs::CObservationOdometry::Ptr odometry;  //!< with each scan
	mrpt::obs::CObservationImage::Ptr image;        //!< null: no image now
};

class CSimSession
{
public:
	/** Creates outDir/<name>.rawlog (written to a .tmp until finish()) and
	 * outDir/<name>_Images/. */
	CSimSession(
	    const TWorld& world, const TSimOptions& opts,
	    const mrpt::math::TPose2D& start, const std::string& outDir,
	    const std::string& name = "sim");
	~CSimSession();

	/** Applies (v, w), advances one dt, records what the sensors give. */
	TSimStepData step(double v, double w);

	/** Closes the rawlog and writes ground_truth.json (both atomically).
	 * Idempotent. */
	void finish();

	const CSimRobot& robot() const { return m_robot; }
	const TWorld& world() const { return m_world; }
	const TTrueGvg& trueGvg() const { return m_gvg; }
	size_t scans() const { return m_scans; }
	size_t images() const { return m_images; }
	/** Times the footprint touched a wall (entering contact counts once). */
	size_t collisions() const { return m_collisions; }
	std::string rawlogPath() const { return m_rawlogPath; }
	std::string groundTruthPath() const
	{
		return m_outDir + "/ground_truth.json";
	}
	/** Distance from the robot centre to the nearest wall [m]. */
	double clearance() const;

private:
	void writeObject(const mrpt::serialization::CSerializable& o);
	void recordScan(TSimStepData& out);
	void recordImage(TSimStepData& out);
	void writeGroundTruth() const;

	TWorld m_world;
	TSimOptions m_opts;
	std::string m_outDir, m_name, m_rawlogPath, m_imagesDir;
	std::mt19937 m_rng;
	CSimRobot m_robot;
	CLaserSimulator m_laser;
	std::unique_ptr<CWorldRenderer> m_renderer;
	TTrueGvg m_gvg;
	mrpt::io::CFileOutputStream m_rawlog;
	bool m_finished = false, m_inCollision = false;
	size_t m_scans = 0, m_images = 0, m_collisions = 0;
	std::ostringstream m_collisionsJson;  //!< where each collision began
	double m_nextScan = 0, m_nextImage = 0;
	mrpt::math::TPose2D m_lastOdometry;
	std::vector<mrpt::obs::CObservation::Ptr> m_pendingImages;  //!< SF layout
	std::ostringstream m_posesJson, m_imagesJson;  //!< ground truth pieces
};

/** The epoch of simulated timestamps (2020-01-01T00:00:00 UTC): fixed, so
 * the same seed gives byte-identical rawlogs. */
double simulationEpoch();

}  // namespace gvgmap::sim
