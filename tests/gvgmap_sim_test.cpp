/* gvgmap-sim end to end: what it records is what rawlog-grabber would
 * (stock MRPT classes and tools read it), seeds reproduce byte-identical
 * rawlogs, the ground truth matches the world, bad input is refused. */
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/sim/worldLoader.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <nlohmann/json.hpp>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
std::string simApp()
{
	return std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-sim";
}
std::string world(const std::string& name)
{
	return std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/" + name;
}
TRun runSim(const std::vector<std::string>& args, const std::string& dir)
{
	std::string cmd = shellQuote(simApp());
	for (const auto& a : args)
		cmd += " " + shellQuote(a);
	return runShell(cmd + " --quiet", dir);
}
nlohmann::json readJson(const std::string& path)
{
	return nlohmann::json::parse(readText(path));
}
}  // namespace

TEST(gvgmap_sim, recordsWhatStockMrptReadsAndTheTruth)
{
	const std::string dir = freshDir("sim_t");
	const auto r = runSim(
	    {"--world", world("t_junction.yaml"), "--waypoints", "-8,0;0,0;0,5",
	     "--out", dir + "/out", "--seed", "4"},
	    dir);
	ASSERT_EQ(r.exitCode, 0) << r.err;
	mrpt::obs::CRawlog log;
	ASSERT_TRUE(log.loadFromRawLogFile(dir + "/out/sim.rawlog"));
	size_t scans = 0, odos = 0, images = 0;
	bool firstOdo = true;
	for (size_t i = 0; i < log.size(); i++)
	{
		const auto o = log.getAsGeneric(i);
		if (auto s =
		        std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		            o))
		{
			scans++;
			EXPECT_EQ(s->getScanSize(), 361u);
			EXPECT_EQ(s->sensorLabel, "LASER");
		}
		else if (
		    auto d =
		        std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(o))
		{
			// The odometry frame is the world frame at the start.
			if (firstOdo)
			{
				EXPECT_NEAR(d->odometry.x(), -8.0, 0.02);
				EXPECT_NEAR(d->odometry.y(), 0.0, 0.02);
				firstOdo = false;
			}
			odos++;
		}
		else if (
		    auto im =
		        std::dynamic_pointer_cast<mrpt::obs::CObservationImage>(o))
		{
			images++;
			EXPECT_TRUE(im->image.isExternallyStored());
			EXPECT_TRUE(fs::exists(
			    dir + "/out/sim_Images/" + im->image.getExternalStorageFile()));
			EXPECT_EQ(im->cameraParams.ncols, 640u);
		}
	}
	EXPECT_EQ(scans, odos);
	// About 11 m at <= 0.5 m/s: > 22 s of laser at 10 Hz, images at 5 Hz.
	EXPECT_GT(scans, 200u);
	EXPECT_NEAR(static_cast<double>(images), scans / 2.0, 2.0);

	const auto gt = readJson(dir + "/out/ground_truth.json");
	EXPECT_EQ(gt["poses"].size(), scans);
	EXPECT_EQ(gt["images"].size(), images);
	EXPECT_EQ(gt["collisions"].get<int>(), 0);
	// The path ends at its last waypoint.
	EXPECT_NEAR(gt["poses"].back()["x"].get<double>(), 0.0, 0.2);
	EXPECT_NEAR(gt["poses"].back()["y"].get<double>(), 5.0, 0.2);
	// Landmarks seen by the camera: some images see posters, with corners.
	size_t withLandmarks = 0;
	for (const auto& im : gt["images"])
		if (!im["landmarks"].empty())
		{
			withLandmarks++;
			EXPECT_EQ(im["landmarks"][0]["corners_px"].size(), 4u);
		}
	EXPECT_GT(withLandmarks, images / 4);
	// The truth: one degree-3 meet-point, at (0, 0.25) (equidistant to the
	// south wall and the two corners of the branch).
	gvgmap::sim::TTruthScene scene;
	const auto truth =
	    gvgmap::sim::readGroundTruthGvg(dir + "/out/ground_truth.json", &scene);
	size_t junctions = 0;
	for (const auto& m : truth.meetPoints)
		if (m.degree == 3)
		{
			junctions++;
			EXPECT_NEAR(m.position.x, 0.0, 0.02);
			EXPECT_NEAR(m.position.y, 0.25, 0.02);
		}
	EXPECT_EQ(junctions, 1u);
	// The world's walls and the true path, for gvgmap-eval's picture.
	const auto walls = gvgmap::sim::loadWorld(world("t_junction.yaml")).walls;
	ASSERT_EQ(scene.walls.size(), walls.size());
	for (size_t i = 0; i < walls.size(); i++)
	{
		EXPECT_NEAR(scene.walls[i].first.x, walls[i].a.x, 1e-9) << i;
		EXPECT_NEAR(scene.walls[i].second.y, walls[i].b.y, 1e-9) << i;
	}
	ASSERT_EQ(scene.path.size(), scans);
	EXPECT_NEAR(scene.path.back().y, 5.0, 0.2);

	// The stock tool reads it too.
	const auto info = runShell(
	    "rawlog-edit --info -i " + shellQuote(dir + "/out/sim.rawlog"), dir);
	EXPECT_EQ(info.exitCode, 0) << info.err;
	EXPECT_TRUE(contains(info.out, "LASER")) << info.out;
	EXPECT_TRUE(contains(info.out, "CAMERA")) << info.out;
}

TEST(gvgmap_sim, sameSeedSameBytesOtherSeedOtherBytes)
{
	const std::string dir = freshDir("sim_seed");
	auto run = [&](const std::string& out, const std::string& seed)
	{
		const auto r = runSim(
		    {"--world", world("l_turn.yaml"), "--waypoints", "1,0;6,0", "--out",
		     dir + "/" + out, "--seed", seed, "--no-camera"},
		    dir);
		EXPECT_EQ(r.exitCode, 0) << r.err;
		return readText(dir + "/" + out + "/sim.rawlog");
	};
	const std::string a = run("a", "7"), b = run("b", "7"), c = run("c", "8");
	// The shipped ini holds the defaults: same bytes.
	const auto r = runSim(
	    {"--world", world("l_turn.yaml"), "--waypoints", "1,0;6,0", "--out",
	     dir + "/d", "--seed", "7", "--no-camera", "--config",
	     std::string(GVGMAP_SOURCE_DIR) + "/config-ini/gvgmap-sim.ini"},
	    dir);
	EXPECT_EQ(r.exitCode, 0) << r.err;
	EXPECT_TRUE(a == readText(dir + "/d/sim.rawlog"))
	    << "config-ini/gvgmap-sim.ini is not the defaults";
	ASSERT_GT(a.size(), 10000u);
	EXPECT_TRUE(a == b) << "same seed, different rawlogs";
	EXPECT_FALSE(a == c) << "other seed, same rawlog";
	EXPECT_FALSE(fs::exists(dir + "/a/sim_Images"))
	    << "--no-camera writes images";
}

TEST(gvgmap_sim, sensoryFrameLayoutReadsAsActionsAndFrames)
{
	const std::string dir = freshDir("sim_sf");
	writeText(dir + "/sf.ini", "[simulation]\nrawlog_layout = sensory_frame\n");
	const auto r = runSim(
	    {"--world", world("straight.yaml"), "--waypoints", "2,0;5,0", "--out",
	     dir + "/out", "--config", dir + "/sf.ini"},
	    dir);
	ASSERT_EQ(r.exitCode, 0) << r.err;
	mrpt::obs::CRawlog log;
	ASSERT_TRUE(log.loadFromRawLogFile(dir + "/out/sim.rawlog"));
	size_t actions = 0, frames = 0, images = 0;
	for (size_t i = 0; i < log.size(); i++)
	{
		if (log.getType(i) == mrpt::obs::CRawlog::etActionCollection)
			actions++;
		if (log.getType(i) == mrpt::obs::CRawlog::etSensoryFrame)
		{
			frames++;
			images += log.getAsObservations(i)->size() - 1;
		}
	}
	EXPECT_GT(frames, 40u);
	EXPECT_EQ(actions, frames);
	EXPECT_GT(images, frames / 3);
}

TEST(gvgmap_sim, badInputGivesOneLineErrors)
{
	const std::string dir = freshDir("sim_bad");
	auto r = runSim(
	    {"--world", dir + "/nope.yaml", "--waypoints", "0,0;1,0", "--out",
	     dir + "/o"},
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "nope.yaml")) << r.err;
	EXPECT_EQ(countOf(r.err, "\n"), 1u) << r.err;

	writeText(dir + "/bad.yaml", "walls:\n  - {points: [[0, 0], [1, x]]}\n");
	r = runSim(
	    {"--world", dir + "/bad.yaml", "--waypoints", "0,0;1,0", "--out",
	     dir + "/o"},
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "bad.yaml: walls[0].points[1][1]")) << r.err;

	r = runSim(
	    {"--world", world("straight.yaml"), "--waypoints", "2,0;abc", "--out",
	     dir + "/o"},
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "abc")) << r.err;

	r = runSim(
	    {"--world", dir + "/map.png", "--waypoints", "1,1;2,2", "--out",
	     dir + "/o"},
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "map.png")) << r.err;
}

TEST(gvgmap_sim, ctrlCKeepsWhatWasRecorded)
{
	const std::string dir = freshDir("sim_int");
	// A long drive (about 160 s simulated, tens of seconds of rendering)
	// interrupted after 3 s.
	const auto r = runShell(
	    "timeout --preserve-status -s INT 3 " + shellQuote(simApp()) +
	        " --quiet --world " + shellQuote(world("grid3x3.yaml")) +
	        " --waypoints '0,0;20,0;20,20;0,20;0,0;20,0' --out " +
	        shellQuote(dir + "/out"),
	    dir);
	EXPECT_EQ(r.exitCode, 130) << r.err;
	EXPECT_TRUE(contains(r.err, "interrupted")) << r.err;
	EXPECT_TRUE(tmpFilesIn(dir + "/out").empty());
	mrpt::obs::CRawlog log;
	ASSERT_TRUE(log.loadFromRawLogFile(dir + "/out/sim.rawlog"));
	const auto gt = readJson(dir + "/out/ground_truth.json");
	size_t scans = 0;
	for (size_t i = 0; i < log.size(); i++)
		if (std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		        log.getAsGeneric(i)))
			scans++;
	EXPECT_GT(scans, 5u);
	EXPECT_EQ(gt["poses"].size(), scans);
	EXPECT_LT(gt["sim_time_s"].get<double>(), 150.0);
}

TEST(gvgmap_sim, collisionsAreCountedWhereTheyBegin)
{
	// The straight corridor has walls at y = +-1: a waypoint beyond the
	// north wall makes the robot (radius 0.25 m) touch it at y = 0.75.
	const std::string dir = freshDir("sim_collision");
	const auto r = runSim(
	    {"--world", world("straight.yaml"), "--waypoints", "5,0;6,3", "--out",
	     dir + "/out", "--no-camera", "--max-time", "30"},
	    dir);
	ASSERT_TRUE(r.exitCode == 0 || r.exitCode == 2) << r.err;
	const auto gt = readJson(dir + "/out/ground_truth.json");
	ASSERT_GE(gt["collisions"].get<int>(), 1);
	ASSERT_EQ(gt["collision_poses"].size(), gt["collisions"].get<size_t>());
	const auto& c = gt["collision_poses"][0];
	EXPECT_NEAR(c["y"].get<double>(), 0.75, 0.03);
	EXPECT_GT(c["x"].get<double>(), 5.0);
	EXPECT_LT(c["x"].get<double>(), 6.5);
	EXPECT_GT(c["t"].get<double>(), 0.0);
}
