/* Real-data evaluation (issue 2): gvgmap-build's pipeline on the CARMEN
 * corrected logs, scored against the grid-Voronoi junctions of the logged
 * poses (gvgmap-eval's computation). Label "integration"; needs ../shared. */
#include <gtest/gtest.h>
#include <gvgmap/mapping/CMapBuilderApp.h>
#include <gvgmap/mapping/referenceEval.h>

#include <filesystem>
#include <fstream>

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
	std::ofstream(out + "/eval.json") << gvgmap::mapping::evalToJson(ev, {});
	std::cout << c.log << ": precision " << ev.stats.precision << " recall "
	          << ev.stats.recall << " (" << ev.detected.size() << " detected, "
	          << ev.reference.size() << " reference), median error "
	          << ev.stats.median_error << " m\n";
	EXPECT_GT(ev.reference.size(), 40u);
	EXPECT_GE(ev.stats.precision, c.minPrecision);
	EXPECT_GE(ev.stats.recall, c.minRecall);
	EXPECT_LT(ev.stats.median_error, c.maxMedianError);
}
}  // namespace

TEST(carmenEval, intelMeetPointsMatchReferenceJunctions)
{
	// measured: 0.69 / 0.69, median error 0.14 m
	evaluate({"intel-corrected.log.gz", 0.65, 0.65, 0.25});
}

TEST(carmenEval, freiburg079MeetPointsMatchReferenceJunctions)
{
	// measured: 0.64 / 0.70, median error 0.35 m
	evaluate({"freiburg-079-corrected.log.gz", 0.6, 0.65, 0.45});
}
