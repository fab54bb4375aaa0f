/* Real-data evaluation (issue 2): gvgmap-build's pipeline on the CARMEN
 * corrected logs, scored against the grid-Voronoi junctions of the logged
 * poses (gvgmap-eval's computation). Label "integration"; needs ../shared. */
#include <gtest/gtest.h>
#include <gvgmap/mapping/CMapBuilderApp.h>
#include <gvgmap/mapping/referenceEval.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace
{
struct TCase
{
	const char* log;
	double minPrecision, minRecall;  // floors below today's measurements
	double maxMedianError;           // [m]
};

void evaluate(const TCase& c)
{
	const std::string log =
	    std::string(GVGMAP_SHARED_DIR) + "/datasets/carmen/" + c.log;
	if (!std::filesystem::exists(log))
		GTEST_SKIP() << log
		             << " is absent (../shared/datasets not beside the repo)";
	const std::string out =
	    std::string(GVGMAP_BINARY_DIR) + "/test-output/eval-" + c.log;
	gvgmap::mapping::CMapBuilderApp app;
	app.quiet = true;
	app.options.write_annotated_rawlog = false;
	const auto r = app.run(log, out);
	EXPECT_FALSE(r.partial) << r.error;
	const auto ev = gvgmap::mapping::evaluateAgainstLog(r.graph, log);
	const std::string text = gvgmap::mapping::evalToJson(ev, {});
	std::ofstream(out + "/eval.json") << text;
	// The JSON lists the points and pairs: every pair within the radius.
	const auto j = nlohmann::json::parse(text);
	ASSERT_EQ(j["reference_points"].size(), ev.reference.size());
	ASSERT_EQ(j["detected_points"].size(), ev.detected.size());
	ASSERT_EQ(j["matches"].size(), ev.stats.true_positives);
	for (const auto& m : j["matches"])
	{
		const auto& d = j["detected_points"][m[0].get<size_t>()];
		const auto& ref = j["reference_points"][m[1].get<size_t>()];
		EXPECT_LE(
		    std::hypot(
		        d[0].get<double>() - ref[0].get<double>(),
		        d[1].get<double>() - ref[1].get<double>()),
		    1.0);
	}
	std::cout << c.log << ": precision " << ev.stats.precision << " recall "
	          << ev.stats.recall << " (" << ev.detected.size() << " detected, "
	          << ev.reference.size() << " reference), median error "
	          << ev.stats.median_error << " m\n";
	EXPECT_GT(ev.reference.size(), 40u);
	// The picture's walls (free cells by a cell not free) bound the free
	// space the reference junctions lie in: each junction is clear of them
	// (the skeleton keeps clearance >= 0.25 m), and has one within 3 m.
	EXPECT_GT(ev.freeBorder.size(), 5000u);
	for (const auto& ref : ev.reference)
	{
		double nearest = 1e9;
		for (const auto& b : ev.freeBorder)
			nearest = std::min(nearest, (b - ref).norm());
		EXPECT_GT(nearest, 0.2) << ref.x << ", " << ref.y;
		EXPECT_LT(nearest, 3.0) << ref.x << ", " << ref.y;
	}
	EXPECT_GE(ev.stats.precision, c.minPrecision);
	EXPECT_GE(ev.stats.recall, c.minRecall);
	EXPECT_LT(ev.stats.median_error, c.maxMedianError);
}
}  // namespace

TEST(carmenEval, intelMeetPointsMatchReferenceJunctions)
{
	// measured: 0.875 / 0.67, median error 0.14 m (0.80 / 0.67 before the
	// exits the whole log closes were dropped at the end; 0.77 / 0.67
	// before the reference counted the crossing at (5.7, 0.9), a 2x2 block of
	// its skeleton; 0.72 / 0.67 before junctions needed three exits the seen
	// walls do not close)
	evaluate({"intel-corrected.log.gz", 0.85, 0.65, 0.25});
}

TEST(carmenEval, freiburg079MeetPointsMatchReferenceJunctions)
{
	// measured: 0.82 / 0.70, median error 0.31 m (0.76 / 0.73 before the
	// exits the whole log closes were dropped at the end; 0.72 / 0.80 before
	// junctions needed three exits the seen walls do not close: four true
	// ones, whose way bends behind a room's wall or furniture, are lost;
	// 0.68 / 0.80 with the wider re-visit gate, 0.64 / 0.70 before the
	// offset-door pairs were split)
	evaluate({"freiburg-079-corrected.log.gz", 0.8, 0.68, 0.45});
}
