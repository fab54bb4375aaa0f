#include <gvgmap/gvg/geometry.h>
#include <gvgmap/sim/CSimSession.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace gvgmap::sim
{
using gvgmap::topo::jsonNumber;
using gvgmap::topo::jsonQuote;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

double simulationEpoch()
{
	return 1577836800.0;
}

void TSimOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string&)
{
	const std::string s = "simulation";
	MRPT_LOAD_CONFIG_VAR(dt, double, c, s);
	rawlog_layout = c.read_string(s, "rawlog_layout", rawlog_layout);
	odometry_label = c.read_string(s, "odometry_label", odometry_label);
	MRPT_LOAD_CONFIG_VAR(camera_enabled, bool, c, s);
	seed = static_cast<uint32_t>(c.read_uint64_t(s, "seed", seed));
	ASSERT_GT_(dt, 0.0);
	ASSERT_LE_(dt, 0.05);
	ASSERTMSG_(
	    rawlog_layout == "observations" || rawlog_layout == "sensory_frame",
	    "[simulation] rawlog_layout must be observations or sensory_frame");
	laser.loadFromConfigFile(c, "laser");
	robot.loadFromConfigFile(c, "robot");
	camera.loadFromConfigFile(c, "camera");
	gvg.loadFromConfigFile(c, "ground_truth");
}

void TSimOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string&) const
{
	const std::string s = "simulation";
	MRPT_SAVE_CONFIG_VAR_COMMENT(dt, "[s] simulation time step (<= 0.05)");
	c.write(
	    s, "rawlog_layout", rawlog_layout, 30, 50,
	    "observations | sensory_frame");
	c.write(s, "odometry_label", odometry_label, 30, 50, "odometry label");
	MRPT_SAVE_CONFIG_VAR_COMMENT(camera_enabled, "render camera images");
	c.write(s, "seed", static_cast<uint64_t>(seed), 30, 50, "random seed");
	laser.saveToConfigFile(c, "laser");
	robot.saveToConfigFile(c, "robot");
	camera.saveToConfigFile(c, "camera");
	gvg.saveToConfigFile(c, "ground_truth");
}

namespace
{

std::string poseJson(const mrpt::poses::CPose3D& p)
{
	return "[" + jsonNumber(p.x()) + ", " + jsonNumber(p.y()) + ", " +
	       jsonNumber(p.z()) + ", " + jsonNumber(p.yaw()) + ", " +
	       jsonNumber(p.pitch()) + ", " + jsonNumber(p.roll()) + "]";
}

std::string tscJson(const mrpt::poses::CPose3D& p)
{
	return "{\"x\": " + jsonNumber(p.x()) + ", \"y\": " + jsonNumber(p.y()) +
	       ", \"z\": " + jsonNumber(p.z()) +
	       ", \"alpha\": " + jsonNumber(p.yaw()) +
	       ", \"beta\": " + jsonNumber(p.pitch()) +
	       ", \"gamma\": " + jsonNumber(p.roll()) + "}";
}
}  // namespace

CSimSession::CSimSession(
    const TWorld& world, const TSimOptions& opts, const TPose2D& start,
    const std::string& outDir, const std::string& name)
    : m_world(world),
      m_opts(opts),
      m_outDir(outDir),
      m_name(name),
      m_rng(opts.seed),
      m_robot(opts.robot, start),
      m_laser(world, opts.laser),
      m_lastOdometry(start)
{
	std::filesystem::create_directories(outDir);
	m_rawlogPath = outDir + "/" + name + ".rawlog";
	m_imagesDir = outDir + "/" + name + "_Images";
	if (opts.camera_enabled)
	{
		std::filesystem::create_directories(m_imagesDir);
		m_renderer = std::make_unique<CWorldRenderer>(world);
	}
	m_gvg = computeGroundTruthGvg(world, opts.gvg);
	if (!m_rawlog.open(m_rawlogPath + ".tmp"))
		throw std::runtime_error(m_rawlogPath + ".tmp: cannot write");
}

CSimSession::~CSimSession()
{
	try
	{
		finish();
	}
	catch (...)
	{
	}
}

double CSimSession::clearance() const
{
	const auto p = m_robot.truePose();
	double best = std::numeric_limits<double>::infinity();
	for (const auto& w : m_world.walls)
		best = std::min(best, gvg::distancePointSegment({p.x, p.y}, w.a, w.b));
	return best;
}

void CSimSession::writeObject(const mrpt::serialization::CSerializable& o)
{
	auto arch = mrpt::serialization::archiveFrom(m_rawlog);
	arch << o;
}

TSimStepData CSimSession::step(double v, double w)
{
	ASSERT_(!m_finished);
	TSimStepData out;
	m_robot.setVelocity(v, w);
	m_robot.step(m_opts.dt);
	const double t = m_robot.time();
	const bool touching = clearance() < m_opts.robot.radius;
	if (touching && !m_inCollision)
	{
		m_collisions++;
		const auto p = m_robot.truePose();
		m_collisionsJson << (m_collisions > 1 ? ",\n" : "")
		                 << "    {\"t\": " << jsonNumber(t)
		                 << ", \"x\": " << jsonNumber(p.x)
		                 << ", \"y\": " << jsonNumber(p.y) << "}";
	}
	m_inCollision = touching;
	// Sensor instants are multiples of their periods (no drift).
	if (t + 1e-9 >= m_nextScan)
	{
		recordScan(out);
		m_nextScan = (m_scans) / m_opts.laser.rate_hz;
	}
	if (m_renderer && t + 1e-9 >= m_nextImage)
	{
		recordImage(out);
		m_nextImage = m_images / m_opts.camera.rate_hz;
	}
	return out;
}

void CSimSession::recordScan(TSimStepData& out)
{
	const double t = m_robot.time();
	const auto stamp = mrpt::Clock::fromDouble(simulationEpoch() + t);
	const TPose2D truth = m_robot.truePose();
	auto scan = mrpt::obs::CObservation2DRangeScan::Create();
	m_laser.simulate(truth, *scan, m_rng);
	scan->timestamp = stamp;
	const TPose2D odo = m_robot.readOdometry(m_rng);
	auto odom = mrpt::obs::CObservationOdometry::Create();
	odom->timestamp = stamp;
	odom->sensorLabel = m_opts.odometry_label;
	odom->odometry = mrpt::poses::CPose2D(odo);
	odom->hasVelocities = true;
	odom->velocityLocal =
	    mrpt::math::TTwist2D(m_robot.trueV(), 0, m_robot.trueW());
	if (m_opts.rawlog_layout == "observations")
	{
		writeObject(*odom);
		writeObject(*scan);
	}
	else
	{
		mrpt::obs::CActionCollection acts;
		mrpt::obs::CActionRobotMovement2D mov;
		mov.timestamp = stamp;
		mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mm;
		mov.computeFromOdometry(mrpt::poses::CPose2D(odo - m_lastOdometry), mm);
		acts.insert(mov);
		writeObject(acts);
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scan);
		for (auto& img : m_pendingImages)
			sf.insert(img);
		m_pendingImages.clear();
		writeObject(sf);
	}
	m_lastOdometry = odo;
	if (m_scans)
		m_posesJson << ",\n";
	m_posesJson << "    {\"t\": " << jsonNumber(t)
	            << ", \"x\": " << jsonNumber(truth.x)
	            << ", \"y\": " << jsonNumber(truth.y)
	            << ", \"yaw\": " << jsonNumber(truth.phi) << ", \"odometry\": ["
	            << jsonNumber(odo.x) << ", " << jsonNumber(odo.y) << ", "
	            << jsonNumber(odo.phi) << "]}";
	m_scans++;
	out.scan = scan;
	out.odometry = odom;
}

void CSimSession::recordImage(TSimStepData& out)
{
	const auto& C = m_opts.camera;
	const double t = m_robot.time();
	const double pan = C.panAt(t), tilt = C.tilt();
	const auto laserPose = m_opts.laser.sensorPose();
	const auto truth = m_robot.truePose();
	const mrpt::poses::CPose3D robot3D{mrpt::poses::CPose2D(truth)};
	const auto trueCam =
	    robot3D + cameraPoseOnRobot(laserPose, C.trueTsc(), pan, tilt);
	TFrameEffects fx;
	std::normal_distribution<double> n01(0, 1);
	fx.gain = 1 + m_world.lighting.frame_gain_std * n01(m_rng);
	fx.offset = m_world.lighting.frame_offset_std * n01(m_rng);
	fx.noise_std = C.noise_std;
	if (C.motion_blur)
		fx.motion_blur_px = std::abs(m_robot.trueW()) * C.exposure_s * C.fx;
	const auto cam = C.intrinsics();
	TRenderedFrame frame = m_renderer->render(trueCam, cam, fx, m_rng);

	char name[64];
	std::snprintf(
	    name, sizeof(name), "%s_%06zu.%s", C.sensor_label.c_str(), m_images,
	    C.image_format.c_str());
	const std::string file = m_imagesDir + "/" + name;
	// Atomic: an interrupted run never leaves a truncated image.
	const std::string tmp = file + ".tmp." + C.image_format;
	if (!frame.image.saveToFile(tmp, 95))
		throw std::runtime_error(tmp + ": cannot write image");
	std::filesystem::rename(tmp, file);

	auto obs = mrpt::obs::CObservationImage::Create();
	obs->timestamp = mrpt::Clock::fromDouble(simulationEpoch() + t);
	obs->sensorLabel = C.sensor_label;
	obs->cameraParams = cam;
	obs->cameraPose = cameraPoseOnRobot(laserPose, C.nominalTsc(), pan, tilt);
	obs->image.setExternalStorage(name);
	if (m_opts.rawlog_layout == "observations")
		writeObject(*obs);
	else
		m_pendingImages.push_back(obs);

	if (m_images)
		m_imagesJson << ",\n";
	m_imagesJson << "    {\"file\": " << jsonQuote(m_name + "_Images/" + name)
	             << ", \"t\": " << jsonNumber(t)
	             << ", \"pan\": " << jsonNumber(pan)
	             << ", \"tilt\": " << jsonNumber(tilt)
	             << ", \"camera_pose_world\": " << poseJson(trueCam)
	             << ", \"gain\": " << jsonNumber(fx.gain)
	             << ", \"offset\": " << jsonNumber(fx.offset)
	             << ", \"landmarks\": [";
	for (size_t i = 0; i < frame.landmarks.size(); i++)
	{
		const auto& l = frame.landmarks[i];
		m_imagesJson << (i ? ", " : "") << "{\"id\": " << jsonQuote(l.id)
		             << ", \"corners_px\": [";
		for (int k = 0; k < 4; k++)
			m_imagesJson << (k ? ", " : "") << "[" << jsonNumber(l.corners[k].x)
			             << ", " << jsonNumber(l.corners[k].y) << "]";
		m_imagesJson << "], \"visible_fraction\": "
		             << jsonNumber(l.visible_fraction) << "}";
	}
	m_imagesJson << "]}";
	m_images++;
	out.image = obs;
}

void CSimSession::writeGroundTruth() const
{
	const auto& C = m_opts.camera;
	const auto cam = C.intrinsics();
	topo::writeTextFileAtomically(
	    groundTruthPath(),
	    [&](std::ostream& s)
	    {
		    s << "{\n  \"format\": \"gvgmap-ground-truth\", \"version\": 1,\n";
		    s << "  \"world\": {\"name\": " << jsonQuote(m_world.name)
		      << ", \"file\": " << jsonQuote(m_world.source_file)
		      << ", \"frame\": \"world (ROS map_server frame for grid "
		         "worlds)\",\n    \"walls\": [";
		    // The obstacles the true GVG comes from, for pictures of it.
		    for (size_t i = 0; i < m_world.walls.size(); i++)
		    {
			    const auto& w = m_world.walls[i];
			    s << (i ? ", " : "") << "[" << jsonNumber(w.a.x) << ", "
			      << jsonNumber(w.a.y) << ", " << jsonNumber(w.b.x) << ", "
			      << jsonNumber(w.b.y) << "]";
		    }
		    s << "]},\n";
		    s << "  \"rawlog\": " << jsonQuote(m_name + ".rawlog") << ",\n";
		    s << "  \"seed\": " << m_opts.seed << ",\n";
		    s << "  \"time_epoch\": " << jsonNumber(simulationEpoch()) << ",\n";
		    s << "  \"laser\": {\"label\": "
		      << jsonQuote(m_opts.laser.sensor_label)
		      << ", \"pose_on_robot\": " << poseJson(m_opts.laser.sensorPose())
		      << "},\n";
		    s << "  \"camera\": {\"label\": " << jsonQuote(C.sensor_label)
		      << ", \"ncols\": " << cam.ncols << ", \"nrows\": " << cam.nrows
		      << ", \"fx\": " << jsonNumber(cam.fx())
		      << ", \"fy\": " << jsonNumber(cam.fy())
		      << ", \"cx\": " << jsonNumber(cam.cx())
		      << ", \"cy\": " << jsonNumber(cam.cy()) << ", \"dist\": ["
		      << jsonNumber(cam.k1()) << ", " << jsonNumber(cam.k2()) << ", "
		      << jsonNumber(cam.p1()) << ", " << jsonNumber(cam.p2()) << ", "
		      << jsonNumber(cam.k3())
		      << "], \"T_sc_true\": " << tscJson(C.trueTsc())
		      << ", \"T_sc_nominal\": " << tscJson(C.nominalTsc()) << "},\n";
		    s << "  \"gvg\": " << trueGvgToJson(m_gvg) << ",\n";
		    s << "  \"landmarks\": [";
		    for (size_t i = 0; i < m_world.landmarks.size(); i++)
		    {
			    const auto& l = m_world.landmarks[i];
			    s << (i ? ",\n" : "\n") << "    {\"id\": " << jsonQuote(l.id)
			      << ", \"type\": " << jsonQuote(landmarkTypeName(l.type))
			      << ", \"width\": " << jsonNumber(l.width())
			      << ", \"height\": " << jsonNumber(l.height)
			      << ", \"corners\": [";
			    const auto c = l.corners();
			    for (int k = 0; k < 4; k++)
				    s << (k ? ", " : "") << "[" << jsonNumber(c[k].x) << ", "
				      << jsonNumber(c[k].y) << ", " << jsonNumber(c[k].z)
				      << "]";
			    s << "]}";
		    }
		    s << "\n  ],\n";
		    s << "  \"poses\": [\n" << m_posesJson.str() << "\n  ],\n";
		    s << "  \"images\": [\n" << m_imagesJson.str() << "\n  ],\n";
		    s << "  \"collisions\": " << m_collisions << ",\n";
		    s << "  \"collision_poses\": [\n"
		      << m_collisionsJson.str() << "\n  ],\n";
		    s << "  \"distance_m\": " << jsonNumber(m_robot.distance())
		      << ",\n";
		    s << "  \"sim_time_s\": " << jsonNumber(m_robot.time()) << "\n}\n";
	    });
}

void CSimSession::finish()
{
	if (m_finished)
		return;
	m_finished = true;
	if (!m_pendingImages.empty())
	{
		// Images after the last scan: a frame of their own, no motion.
		mrpt::obs::CActionCollection acts;
		mrpt::obs::CActionRobotMovement2D mov;
		mov.computeFromOdometry(mrpt::poses::CPose2D(), {});
		acts.insert(mov);
		writeObject(acts);
		mrpt::obs::CSensoryFrame sf;
		for (auto& img : m_pendingImages)
			sf.insert(img);
		m_pendingImages.clear();
		writeObject(sf);
	}
	m_rawlog.close();
	std::filesystem::rename(m_rawlogPath + ".tmp", m_rawlogPath);
	writeGroundTruth();
}

}  // namespace gvgmap::sim
