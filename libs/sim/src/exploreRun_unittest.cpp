/* The explorer's access step (Step 1 of the paper's loop) on the simulator:
 * from inside the 12 x 10 m hallway, 3.2 m from the nearest wall and facing
 * a corner, gradient ascent must take the robot onto the GVG. */
#include <gtest/gtest.h>
#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/gvg/geometry.h>
#include <gvgmap/sim/CSimSession.h>
#include <gvgmap/sim/exploreRun.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/sim/worldLoader.h>

#include <filesystem>

using namespace gvgmap;

TEST(exploreRun, gradientAscentFromInsideAHallReachesTheGvg)
{
	const auto world = sim::loadWorld(
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/hallway.yaml");
	sim::TSimOptions so;
	so.camera_enabled = false;
	const std::string out =
	    std::string(GVGMAP_BINARY_DIR) + "/test-output/access-hallway";
	std::filesystem::create_directories(out);
	// The hall spans x in [0, 12], y in [0, 10]; its GVG node is at (6, 5).
	sim::CSimSession session(world, so, {5.175, 3.175, 2.33}, out, "access");
	sim::CSimRobotInterface robot(session, 60.0);
	gvg::CGvgExplorer explorer{gvg::TExplorerOptions()};
	gvg::TRobotScan scan;
	double leftAccessAt = -1;
	while (robot.nextScan(scan))
	{
		double v, w;
		explorer.step(scan, v, w);
		robot.setVelocity(v, w);
		if (explorer.mode() != "access")
		{
			leftAccessAt = scan.time;
			break;
		}
	}
	session.finish();
	ASSERT_GE(leftAccessAt, 0) << "still accessing the GVG after 60 s";
	EXPECT_LT(leftAccessAt, 30.0);
	// On the GVG (the exact one of the world, kept where a 0.3 m robot fits).
	const auto p = session.robot().truePose();
	const auto truth = sim::computeGroundTruthGvg(world);
	double toGvg = 1e9;
	for (const auto& e : truth.edges)
		for (size_t i = 1; i < e.polyline.size(); i++)
			toGvg = std::min(
			    toGvg, gvg::distancePointSegment(
			               {p.x, p.y}, e.polyline[i - 1], e.polyline[i]));
	EXPECT_LT(toGvg, 0.35) << "robot at " << p.x << ", " << p.y;
}
