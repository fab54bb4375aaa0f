/* laser::CWallHeading on the simulator: the walls' directions remove the
 * heading drift of noisy wheel odometry (the defaults of gvgmap-sim). */
#include <gtest/gtest.h>
#include <gvgmap/laser/CWallHeading.h>
#include <gvgmap/sim/CSimSession.h>
#include <gvgmap/sim/worldLoader.h>
#include <mrpt/math/wrap2pi.h>

#include <filesystem>

using namespace gvgmap;

namespace
{
struct THeadingErrors
{
	double odometry = 0, corrected = 0;  //!< [deg] mean |error| over the run
};

/** Drives (v, w) for `seconds` from `start` in `world`, with odometry noise
 * multiplied by `noise`, and returns the heading errors. */
THeadingErrors drive(
    const std::string& world, const mrpt::math::TPose2D& start, double v,
    double w, double seconds, const std::string& name)
{
	const auto wd = sim::loadWorld(
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/" + world +
	    ".yaml");
	sim::TSimOptions so;
	so.camera_enabled = false;
	const std::string out =
	    std::string(GVGMAP_BINARY_DIR) + "/test-output/heading-" + name;
	std::filesystem::create_directories(out);
	sim::CSimSession session(wd, so, start, out, "heading");
	laser::CWallHeading corrector;
	THeadingErrors e;
	std::optional<double> odo0;
	size_t scans = 0;
	while (session.robot().time() < seconds)
	{
		const auto d = session.step(v, w);
		if (!d.scan)
			continue;
		const auto odo = d.odometry->odometry.asTPose();
		const auto fixed = corrector.update(*d.scan, odo);
		const double truth = session.robot().truePose().phi;
		if (!odo0)
			odo0 = odo.phi - truth;
		auto err = [&](double phi) {
			return std::abs(
			    mrpt::RAD2DEG(mrpt::math::wrapToPi(phi - truth - *odo0)));
		};
		e.odometry += err(odo.phi);
		e.corrected += err(fixed.phi);
		scans++;
	}
	session.finish();
	e.odometry /= std::max<size_t>(scans, 1);
	e.corrected /= std::max<size_t>(scans, 1);
	std::cout << name << ": mean heading error odometry " << e.odometry
	          << " deg, corrected " << e.corrected << " deg ("
	          << corrector.accepted() << " matches, " << corrector.rejected()
	          << " rejected)\n";
	return e;
}
}  // namespace

TEST(CWallHeading, turnsInPlaceInAHall)
{
	// Turning on the spot: the odometry's worst case (3 % of the rotation).
	const auto e = drive("hallway", {6, 5, 0}, 0, 0.8, 60, "turns");
	EXPECT_GT(e.odometry, 0.8);    // measured: 1.23 deg
	EXPECT_LT(e.corrected, 0.25);  // measured: 0.12 deg
}

TEST(CWallHeading, drivesAlongACorridor)
{
	const auto e = drive("straight", {1, 0, 0}, 0.5, 0, 30, "straight");
	EXPECT_GT(e.odometry, 0.3);                // measured: 0.48 deg
	EXPECT_LT(e.corrected, 0.5 * e.odometry);  // measured: 0.07 deg
}
