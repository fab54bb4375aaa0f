/* gvgmap-build on damaged, odd or missing input: exit codes, the one-line
 * message, report.json and the partial outputs. */
#include <gtest/gtest.h>
#include <gvgmap/obs/CInputReader.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/registerClasses.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/registerAllClasses.h>
#include <mrpt/core/Clock.h>
#include <mrpt/core/format.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gvgmap_test_helpers.h"
#include "support/syntheticScan.h"

using namespace gvgmap::test;
using mrpt::obs::CObservation2DRangeScan;

namespace
{
void registerClasses()
{
	gvgmap::obs::registerAllClasses();
	gvgmap::topo::registerAllClasses();
}

std::string reportOf(const std::string& outDir)
{
	return readText(outDir + "/report.json");
}

std::vector<std::string> warningsOf(const std::string& report)
{
	const auto w = jsonStringArray(report, "warnings");
	EXPECT_TRUE(w) << "no \"warnings\" array in report.json";
	return w ? *w : std::vector<std::string>();
}

/** Scans in an annotated.rawlog (and checks it reads to the end). */
size_t scansIn(const std::string& rawlog)
{
	auto r = gvgmap::obs::openInput(rawlog);
	size_t n = 0;
	gvgmap::obs::TInputItem it;
	while (r->next(it))
		if (std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs))
			n++;
	EXPECT_FALSE(r->partial()) << r->error();
	return n;
}

/** Damaged input: exit 2, one stderr line naming the file and "object #N",
 * report partial with the same error, every output written, the map holding
 * `scans` scans. */
void expectPartialRun(
    const TRun& run, const std::string& input, const std::string& out,
    size_t objectIndex, size_t scans)
{
	registerClasses();
	EXPECT_EQ(run.exitCode, 2) << run.err;
	EXPECT_EQ(run.signal, 0);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	const std::string where =
	    input + ": object #" + std::to_string(objectIndex) + ": ";
	EXPECT_EQ(lines[0].rfind("gvgmap-build: " + where, 0), 0u) << lines[0];
	EXPECT_TRUE(contains(lines[0], "(partial map written)")) << lines[0];

	const std::string report = reportOf(out);
	ASSERT_TRUE(jsonLooksComplete(report)) << report;
	EXPECT_EQ(jsonBool(report, "partial"), true);
	const auto error = jsonString(report, "error");
	ASSERT_TRUE(error);
	EXPECT_EQ(error->rfind(where, 0), 0u) << *error;
	EXPECT_EQ(error->find('\n'), std::string::npos) << *error;
	EXPECT_TRUE(contains(lines[0], *error)) << lines[0];
	EXPECT_EQ(jsonNumber(report, "scans"), double(scans));

	for (const auto& name : outputNames())
		EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
	EXPECT_TRUE(tmpFilesIn(out).empty());
	gvgmap::topo::CTopoMap map;
	EXPECT_NO_THROW(map.loadFromFile(out + "/map.gvgmap"));
	EXPECT_EQ(double(map.nodes().size()), *jsonNumber(report, "nodes"));
	EXPECT_EQ(scansIn(out + "/annotated.rawlog"), scans);
}

/** SENA, uncompressed, with the end offset of each top-level object. */
struct TSenaBytes
{
	std::vector<uint8_t> bytes;
	std::vector<size_t> ends;
};

const TSenaBytes& senaBytes()
{
	static const TSenaBytes s = []
	{
		TSenaBytes r;
		r.bytes = decompress(senaRawlog());
		r.ends = objectEnds(r.bytes);
		return r;
	}();
	return s;
}

/** Frames among the first k objects of SENA (frame, then action/frame
 * pairs: frames at even indices). */
size_t senaFramesIn(size_t k)
{
	return (k + 1) / 2;
}

#define SKIP_WITHOUT_SENA()                                          \
	if (!fs::exists(senaRawlog()))                                   \
	GTEST_SKIP() << senaRawlog()                                     \
	             << " not found (Debian package mrpt-common): test " \
	                "skipped"

void truncatedSena(bool gzip)
{
	const auto& s = senaBytes();
	ASSERT_EQ(s.ends.size(), 449u);
	ASSERT_EQ(s.ends.back(), s.bytes.size());
	const size_t cut = s.bytes.size() / 2;
	// Objects entirely before the cut are intact; the next one is damaged.
	const size_t intact = static_cast<size_t>(
	    std::upper_bound(s.ends.begin(), s.ends.end(), cut) - s.ends.begin());
	ASSERT_LT(s.ends[intact - 1], cut);
	ASSERT_GT(s.ends[intact], cut);

	const std::string dir =
	    freshDir(gzip ? "bad_input_truncated_gz" : "bad_input_truncated");
	const std::string input = dir + "/sena-half.rawlog";
	writeBytes(input, s.bytes.data(), cut, gzip);
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	expectPartialRun(run, input, out, intact, senaFramesIn(intact));
}
}  // namespace

TEST(GvgmapBuildBadInput, truncatedSenaRawlogIsPartial)
{
	SKIP_WITHOUT_SENA();
	truncatedSena(false);
}

TEST(GvgmapBuildBadInput, truncatedSenaRawlogRegzippedIsPartial)
{
	SKIP_WITHOUT_SENA();
	truncatedSena(true);
}

TEST(GvgmapBuildBadInput, cutGzipStreamIsPartial)
{
	// The gzip file itself cut in half (no gzip trailer): the reader must
	// not take the end of the data for the end of the file.
	SKIP_WITHOUT_SENA();
	const std::string dir = freshDir("bad_input_cut_gzip");
	const std::string input = dir + "/sena-cut.rawlog";
	const std::string gz = readText(senaRawlog());
	ASSERT_GT(gz.size(), 1000u);
	ASSERT_EQ(uint8_t(gz[0]), 0x1f) << "SENA rawlog expected gzipped";
	writeText(input, gz.substr(0, gz.size() / 2));
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	ASSERT_EQ(run.exitCode, 2) << run.err;
	// Where the data stops depends on zlib's buffering: find the index.
	const std::string report = reportOf(out);
	const auto error = jsonString(report, "error");
	ASSERT_TRUE(error);
	const std::string tag = input + ": object #";
	ASSERT_EQ(error->rfind(tag, 0), 0u) << *error;
	const size_t index = std::stoul(error->substr(tag.size()));
	EXPECT_GT(index, 100u);
	EXPECT_LT(index, 449u);
	expectPartialRun(run, input, out, index, senaFramesIn(index));
}

TEST(GvgmapBuildBadInput, corruptContainerSizeIsPartialWithinTheMemoryBudget)
{
	// A flipped byte in the action count of a CActionCollection: MRPT then
	// allocates ~10^9 actions one by one (21 GB of 512-byte blocks before it
	// reaches the end of the file). Under the apps' memory budget (300 MB
	// here, half the RAM by default) that fails at once with bad_alloc.
	SKIP_WITHOUT_SENA();
	const auto& s = senaBytes();
	const size_t k = 101, from = s.ends[k - 1];  // odd objects are actions
	const std::string header =
	    "\x91"
	    "CActionCollection";
	auto bytes = s.bytes;
	ASSERT_EQ(
	    std::string(bytes.begin() + from, bytes.begin() + from + header.size()),
	    header);
	const size_t count = from + header.size() + 1;  // after the version byte
	ASSERT_EQ(bytes[count], 1) << "SENA's actions hold one movement each";
	bytes[count + 3] = 0x3f;  // 1 -> 1056964609 actions
	const std::string dir = freshDir("bad_input_container_size");
	const std::string input = dir + "/sena-count.rawlog";
	writeBytes(input, bytes.data(), bytes.size(), false);
	const std::string out = dir + "/out";
	expectAppIsCurrent();
	std::string cmd = "env GVGMAP_MEMORY_LIMIT_MB=300 " + shellQuote(appPath());
	for (const std::string& a :
	     {"--input", input.c_str(), "--out", out.c_str(), "--quiet"})
		cmd += " " + shellQuote(a);
	const auto run = runShell(cmd, dir);
	expectPartialRun(run, input, out, k, senaFramesIn(k));
	EXPECT_TRUE(contains(
	    run.err, "out of memory while reading it (a corrupt size field?)"))
	    << run.err;
}

namespace
{
/** SENA with 512 noise bytes from the start of object #k (a sensory
 * frame), written gzipped. Noise inside a frame's range data could pass as
 * ranges, so it starts exactly on an object boundary, with a new-style
 * header byte (0x80 | name length) and a bogus class name. */
std::string writeSenaWithGarbage(const std::string& dir, size_t k)
{
	const auto& s = senaBytes();
	EXPECT_EQ(s.ends.size(), 449u);
	const size_t from = s.ends[k - 1];
	auto bytes = s.bytes;
	std::mt19937 rng(20020930);
	for (size_t i = 0; i < 512; i++)
		bytes[from + i] = static_cast<uint8_t>(rng());
	bytes[from] = 0x80 | 12;
	const std::string input = dir + "/sena-garbage.rawlog";
	writeBytes(input, bytes.data(), bytes.size(), true);
	return input;
}
}  // namespace

TEST(GvgmapBuildBadInput, garbageBytesInTheMiddleArePartial)
{
	SKIP_WITHOUT_SENA();
	const std::string dir = freshDir("bad_input_garbage");
	const std::string input = writeSenaWithGarbage(dir, 224);
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	expectPartialRun(run, input, out, 224, senaFramesIn(224));
	EXPECT_TRUE(contains(run.err, "not registered")) << run.err;
}

TEST(GvgmapBuildBadInput, garbageClassNameKeepsReportValidJson)
{
	// The bogus class name read from the noise ends up in the error: it must
	// not make report.json invalid UTF-8 (hence invalid JSON) nor put raw
	// control/non-ASCII bytes on the terminal.
	SKIP_WITHOUT_SENA();
	const std::string dir = freshDir("bad_input_garbage_utf8");
	const std::string input = writeSenaWithGarbage(dir, 224);
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	ASSERT_EQ(run.exitCode, 2) << run.err;
	const std::string report = readText(out + "/report.json");
	EXPECT_TRUE(isValidUtf8(report))
	    << "report.json is not UTF-8: " << *jsonString(report, "error");
	EXPECT_TRUE(isValidUtf8(run.err)) << "stderr is not UTF-8";
	const size_t controls = static_cast<size_t>(std::count_if(
	    run.err.begin(), run.err.end(),
	    [](char c)
	    { return c != '\n' && static_cast<unsigned char>(c) < 0x20; }));
	EXPECT_EQ(controls, 0u) << "control bytes on stderr";
}

TEST(GvgmapBuildBadInput, garbageWithoutClassHeaderIsPartial)
{
	SKIP_WITHOUT_SENA();
	const auto& s = senaBytes();
	// Plain noise (old-style header byte, absurd lengths) on a boundary.
	const size_t k = 100, from = s.ends[k - 1];
	auto bytes = s.bytes;
	std::mt19937 rng(7);
	for (size_t i = 0; i < 4096; i++)
		bytes[from + i] = static_cast<uint8_t>(rng());
	bytes[from] = 0x7f;
	const std::string dir = freshDir("bad_input_garbage2");
	const std::string input = dir + "/sena-noise.rawlog";
	writeBytes(input, bytes.data(), bytes.size(), false);
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	expectPartialRun(run, input, out, k, senaFramesIn(k));
}

namespace
{
/** A corridor 2 m wide along x seen from x = `x` (walls y = +-1). */
CObservation2DRangeScan::Ptr corridorScan(double x, double t)
{
	const std::vector<TWall> walls = {
	    {{-50 - x, 1.0}, {150 - x, 1.0}}, {{-50 - x, -1.0}, {150 - x, -1.0}}};
	auto s = CObservation2DRangeScan::Create(castScan(walls));
	s->sensorLabel = "LASER";
	s->timestamp = mrpt::Clock::fromDouble(t);
	return s;
}

mrpt::obs::CObservationOdometry::Ptr odometry(double x, double t)
{
	auto o = mrpt::obs::CObservationOdometry::Create();
	o->sensorLabel = "ODOMETRY";
	o->timestamp = mrpt::Clock::fromDouble(t);
	o->odometry = mrpt::poses::CPose2D(x, 0, 0);
	return o;
}

/** Writes n pairs (odometry #2i, scan #2i+1) of a robot going down the
 * corridor; returns the file. */
template <class EDIT>
void writeCorridorRawlog(const std::string& file, size_t n, EDIT&& edit)
{
	mrpt::io::CFileGZOutputStream f(file);
	auto arch = mrpt::serialization::archiveFrom(f);
	for (size_t i = 0; i < n; i++)
	{
		const double t = 1000.0 + 0.2 * double(i);
		double x = 0.1 * double(i);
		auto odo = odometry(x, t);
		auto scan = corridorScan(x, t + 0.01);
		edit(i, *odo, *scan);
		arch << *odo << *scan;
	}
}

/** Checks a run that warned but was not damaged (exit 0, nothing on
 * stderr, report complete, not partial, no error) and returns its report. */
std::string expectCleanRun(const TRun& run, const std::string& out)
{
	EXPECT_EQ(run.signal, 0) << "crashed";
	EXPECT_EQ(run.exitCode, 0) << run.err;
	EXPECT_EQ(run.err, "");
	const std::string report = reportOf(out);
	EXPECT_TRUE(jsonLooksComplete(report)) << report;
	EXPECT_EQ(jsonBool(report, "partial"), false);
	EXPECT_EQ(jsonString(report, "error"), std::string(""));
	return report;
}

/** n odometry observations and nothing else. */
void writeOdometryOnlyRawlog(const std::string& file, size_t n)
{
	mrpt::io::CFileGZOutputStream f(file);
	auto arch = mrpt::serialization::archiveFrom(f);
	for (size_t i = 0; i < n; i++)
		arch << *odometry(0.1 * double(i), 1000.0 + 0.2 * double(i));
}
}  // namespace

TEST(GvgmapBuildBadInput, inputWithoutLaserScansExitsOneAndSaysWhatItHolds)
{
	// A readable rawlog with nothing to map (MRPT's range-only and 3D sample
	// rawlogs are such): exit 1, one line naming what the file holds.
	registerClasses();
	const std::string dir = freshDir("bad_input_no_scans");
	const std::string input = dir + "/odometry-only.rawlog";
	writeOdometryOnlyRawlog(input, 7);
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	EXPECT_EQ(run.signal, 0);
	EXPECT_EQ(run.exitCode, 1);
	const std::string error =
	    input +
	    ": no 2D laser scan (CObservation2DRangeScan) to map; it holds "
	    "mrpt::obs::CObservationOdometry x7";
	EXPECT_EQ(
	    splitLines(run.err),
	    std::vector<std::string>{
	        "gvgmap-build: " + error + " (empty map written)"});
	const std::string report = reportOf(out);
	EXPECT_EQ(jsonString(report, "error"), error);
	EXPECT_EQ(jsonBool(report, "partial"), false);
	EXPECT_EQ(jsonNumber(report, "scans"), 0.0);
	EXPECT_EQ(jsonNumber(report, "objects"), 7.0);

	// Scans, but none with the label asked for.
	const std::string labelled = dir + "/labelled.rawlog";
	writeCorridorRawlog(labelled, 5, [](size_t, auto&, auto&) {});
	const std::string ini = dir + "/front.ini";
	writeText(ini, "[output]\nlaser_label = FRONT\n");
	const auto other = buildMap(labelled, dir + "/out2", {"--config", ini});
	EXPECT_EQ(other.exitCode, 1);
	EXPECT_EQ(
	    splitLines(other.err),
	    std::vector<std::string>{
	        "gvgmap-build: " + labelled +
	        ": no 2D scan labelled 'FRONT' (labels seen: 'LASER') (empty map "
	        "written)"});
}

TEST(GvgmapBuildBadInput, unknownClassStopsThePartialMap)
{
	registerClasses();
	const std::string dir = freshDir("bad_input_unknown_class");
	const std::string input = dir + "/unknown.rawlog";
	{
		mrpt::io::CFileOutputStream f(input);
		auto arch = mrpt::serialization::archiveFrom(f);
		for (size_t i = 0; i < 10; i++)
			arch << *odometry(0.1 * double(i), 1.0 + i)
			     << *corridorScan(0.1 * double(i), 1.01 + i);
		// A well-formed object of a class nobody registered (object #20):
		const std::string name = "CObservationNobodyKnows";
		const uint8_t len = static_cast<uint8_t>(0x80 | name.size());
		const uint8_t version = 0, payload = 7, endFlag = 0x88;
		f.Write(&len, 1);
		f.Write(name.data(), name.size());
		f.Write(&version, 1);
		f.Write(&payload, 1);
		f.Write(&endFlag, 1);
		arch << *corridorScan(1.0, 12.0);
	}
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	expectPartialRun(run, input, out, 20, 10);
	EXPECT_TRUE(contains(run.err, "CObservationNobodyKnows")) << run.err;
	EXPECT_TRUE(contains(run.err, "not registered")) << run.err;
}

TEST(GvgmapBuildBadInput, impossibleRangesHeadersAndOdometryAreWarnedAbout)
{
	// What flipped bytes in a rawlog give: ranges of 1e30 and -4.6e20 marked
	// valid (MRPT 2.5.8's occupancy grid aborts in resizeGrid on them), a
	// NaN maxRange, an odometry pose of 1e30 m.
	registerClasses();
	const std::string dir = freshDir("bad_input_impossible_values");
	const std::string input = dir + "/impossible.rawlog";
	constexpr size_t kRanges = 0, kHeader = 9, kOdometry = 12, kN = 30;
	writeCorridorRawlog(
	    input, kN,
	    [&](size_t i, mrpt::obs::CObservationOdometry& odo,
	        CObservation2DRangeScan& scan)
	    {
		    if (i == kRanges)
		    {
			    scan.setScanRange(10, 1e30f);
			    scan.setScanRange(20, -4.6e20f);
			    scan.setScanRange(30, 1e36f);
		    }
		    if (i == kHeader)
			    scan.maxRange = std::numeric_limits<float>::quiet_NaN();
		    if (i == kOdometry)
			    odo.odometry.x(1e30);
	    });
	const std::string out = dir + "/out";
	const std::string report = expectCleanRun(buildMap(input, out), out);
	EXPECT_EQ(jsonNumber(report, "scans"), double(kN - 1));
	const auto scanAt = [&](size_t pair)
	{ return input + ": object #" + std::to_string(2 * pair + 1) + ": "; };
	const std::vector<std::string> expected = {
	    scanAt(kRanges) + "3 ranges negative or beyond maxRange: ignored",
	    scanAt(kHeader) + "impossible maxRange nan m: scan skipped",
	    input + ": object #" + std::to_string(2 * kOdometry) +
	        ": impossible odometry (not finite or beyond 100 km) ignored"};
	EXPECT_EQ(warningsOf(report), expected);
	// The odometry of 1e30 m left no trace: the map stays in the corridor.
	const std::string json = readText(out + "/map.json");
	EXPECT_FALSE(contains(json, "e+30")) << "a pose of 1e30 m in map.json";
	EXPECT_EQ(scansIn(out + "/annotated.rawlog"), kN);
	// annotated.rawlog holds the repaired scan: no-echo returns there.
	auto r = gvgmap::obs::openInput(out + "/annotated.rawlog");
	gvgmap::obs::TInputItem it;
	CObservation2DRangeScan::Ptr first;
	while (!first && r->next(it))
		first = std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
	ASSERT_TRUE(first);
	for (size_t b : {10, 20, 30})
	{
		EXPECT_FALSE(first->getScanRangeValidity(b)) << b;
		EXPECT_EQ(first->getScanRange(b), first->maxRange) << b;
	}
	EXPECT_TRUE(first->getScanRangeValidity(11));
}

TEST(GvgmapBuildBadInput, oddScansAndOdometryAreWarnedAbout)
{
	registerClasses();
	const std::string dir = freshDir("bad_input_odd_scans");
	const std::string input = dir + "/odd.rawlog";
	const double nan = std::numeric_limits<double>::quiet_NaN();
	// Pair i: odometry = object #2i, scan = object #2i+1.
	constexpr size_t kEmpty = 5, kInvalid = 8, kAllNan = 11, kSomeNan = 13,
	                 kBackwards = 16, kJump = 20, kN = 40;
	writeCorridorRawlog(
	    input, kN,
	    [&](size_t i, mrpt::obs::CObservationOdometry& odo,
	        CObservation2DRangeScan& scan)
	    {
		    if (i == kEmpty)
			    scan.resizeScan(0);
		    if (i == kInvalid)
			    for (size_t b = 0; b < scan.getScanSize(); b++)
				    scan.setScanRangeValidity(b, false);
		    if (i == kAllNan)
			    for (size_t b = 0; b < scan.getScanSize(); b++)
			    {
				    scan.setScanRange(b, float(nan));
				    scan.setScanRangeValidity(b, true);
			    }
		    if (i == kSomeNan)
			    for (size_t b = 0; b < scan.getScanSize(); b += 2)
			    {
				    scan.setScanRange(b, float(nan));
				    scan.setScanRangeValidity(b, true);
			    }
		    if (i == kBackwards)
			    scan.timestamp = mrpt::Clock::fromDouble(500.0);
		    if (i >= kJump)  // the robot "teleports" 50 m and stays there
			    odo.odometry.x_incr(50.0);
	    });
	const std::string out = dir + "/out";
	const std::string report = expectCleanRun(buildMap(input, out), out);
	EXPECT_EQ(jsonNumber(report, "scans"), double(kN));
	EXPECT_EQ(jsonNumber(report, "objects"), double(2 * kN));
	EXPECT_EQ(jsonNumber(report, "empty_scans"), 3.0);

	auto at = [&](size_t pair)
	{ return input + ": object #" + std::to_string(2 * pair + 1) + ": "; };
	const std::vector<std::string> expected = {
	    at(kEmpty) + "scan without any valid range",
	    at(kInvalid) + "scan without any valid range",
	    at(kAllNan) + "scan without any valid range",
	    at(kBackwards) + "timestamp goes backwards",
	    at(kJump) + "odometry jump of 50."};
	const auto warnings = warningsOf(report);
	EXPECT_EQ(jsonNumber(report, "warning_count"), double(warnings.size()));
	ASSERT_EQ(warnings.size(), expected.size())
	    << ::testing::PrintToString(warnings);
	for (size_t i = 0; i < expected.size(); i++)
		EXPECT_EQ(warnings[i].rfind(expected[i], 0), 0u)
		    << "expected \"" << expected[i] << "...\", got \"" << warnings[i]
		    << "\"";
	EXPECT_TRUE(contains(warnings.back(), "path broken")) << warnings.back();

	for (const auto& name : outputNames())
		EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
	EXPECT_EQ(countOf(readText(out + "/map.json"), "nan"), 0u);

	// The half-NaN scan still gives finite features:
	auto r = gvgmap::obs::openInput(out + "/annotated.rawlog");
	gvgmap::obs::TInputItem it;
	size_t features = 0, scans = 0;
	while (r->next(it))
	{
		if (std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs))
			scans++;
		auto f =
		    std::dynamic_pointer_cast<gvgmap::obs::CObservationGvgScanFeatures>(
		        it.obs);
		if (!f)
			continue;
		for (const auto& s : f->features.segments)
			EXPECT_TRUE(
			    std::isfinite(s.p0.x) && std::isfinite(s.p0.y) &&
			    std::isfinite(s.p1.x) && std::isfinite(s.p1.y))
			    << "scan " << features;
		if (features == kSomeNan)
		{
			EXPECT_GE(f->features.segments.size(), 2u)
			    << "the valid half of the half-NaN scan gives both walls";
		}
		if (features == kEmpty || features == kInvalid || features == kAllNan)
		{
			EXPECT_EQ(f->features.segments.size(), 0u) << "scan " << features;
		}
		features++;
	}
	EXPECT_FALSE(r->partial()) << r->error();
	EXPECT_EQ(scans, kN);
	EXPECT_EQ(features, kN);
}

namespace
{
/** A CARMEN FLASER line of the 2 m corridor seen from x (181 beams). */
std::string carmenFlaser(double x, double t)
{
	const std::vector<TWall> walls = {
	    {{-50 - x, 1.0}, {150 - x, 1.0}}, {{-50 - x, -1.0}, {150 - x, -1.0}}};
	const auto s = castScan(walls, 181);
	std::string l = "FLASER 181";
	for (size_t i = 0; i < 181; i++)
		l += mrpt::format(" %.3f", s.getScanRange(i));
	l +=
	    mrpt::format(" %.3f 0 0 %.3f 0 0 %.6f nohost %.6f", x, x, t, t + 0.001);
	return l;
}
}  // namespace

TEST(GvgmapBuildBadInput, malformedCarmenLinesAreWarnedWithTheirLine)
{
	const std::string dir = freshDir("bad_input_carmen");
	const std::string input = dir + "/malformed.log";
	std::vector<std::string> lines = {"# CARMEN log written by a test"};
	std::vector<std::pair<size_t, std::string>> bad;  // line, reason
	size_t good = 0;
	for (size_t i = 0; i < 30; i++)
	{
		const double x = 0.1 * double(i), t = 100.0 + 0.2 * double(i);
		std::string l = carmenFlaser(x, t);
		if (i == 3)
			l = "FLASER 181 1.0 2.0 3.0";  // cut short
		else if (i == 7)
			l.replace(l.find(' ', 11), 6, " abc  ");  // a range is no number
		else if (i == 12)
			l = "FLASER -5 1 2 3 4 5 6 7 8 9 10 11 12 13 14";
		else if (i == 18)
			l = "ODOM 1.0 zero 0.5 0 0 0 103.5 nohost 103.5";
		else if (i == 21)
			l = "FLASER 181";
		else
			good++;
		lines.push_back(l);
		if (i == 3 || i == 7 || i == 12 || i == 18 || i == 21)
			bad.emplace_back(lines.size(), l.substr(0, l.find(' ')));
	}
	std::string text;
	for (const auto& l : lines)
		text += l + "\n";
	writeText(input, text);

	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	EXPECT_EQ(run.signal, 0) << "crashed";
	ASSERT_EQ(run.exitCode, 0) << run.err;
	const std::string report = reportOf(out);
	ASSERT_TRUE(jsonLooksComplete(report)) << report;
	EXPECT_EQ(jsonString(report, "format"), std::string("carmen"));
	EXPECT_EQ(jsonBool(report, "partial"), false);
	EXPECT_EQ(jsonNumber(report, "scans"), double(good));
	const auto warnings = warningsOf(report);
	ASSERT_EQ(warnings.size(), bad.size())
	    << ::testing::PrintToString(warnings);
	for (size_t i = 0; i < bad.size(); i++)
	{
		const std::string where =
		    input + ":" + std::to_string(bad[i].first) + ": " + bad[i].second;
		EXPECT_EQ(warnings[i].rfind(where, 0), 0u)
		    << "expected \"" << where << "...\", got \"" << warnings[i] << "\"";
	}
	EXPECT_TRUE(contains(warnings[1], "'abc' is not a number")) << warnings[1];
	EXPECT_TRUE(contains(warnings[3], "'zero' is not a number")) << warnings[3];
	for (const auto& name : outputNames())
		EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
}

TEST(GvgmapBuildBadInput, truncatedGzippedCarmenLogIsPartialAtALine)
{
	registerClasses();
	const std::string dir = freshDir("bad_input_carmen_cut");
	const std::string whole = dir + "/whole.log.gz";
	{
		mrpt::io::CFileGZOutputStream f(whole);
		std::string text = "# corridor\n";
		for (size_t i = 0; i < 400; i++)
			text +=
			    carmenFlaser(0.05 * double(i), 10.0 + 0.1 * double(i)) + "\n";
		f.Write(text.data(), text.size());
	}
	const std::string gz = readText(whole);
	ASSERT_GT(gz.size(), 5000u);
	const std::string input = dir + "/cut.log.gz";
	writeText(input, gz.substr(0, gz.size() / 2));
	const std::string out = dir + "/out";
	const auto run = buildMap(input, out);
	EXPECT_EQ(run.exitCode, 2) << run.err;
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	// "gvgmap-build: FILE:LINE: reason (partial map written)"
	const std::string prefix = "gvgmap-build: " + input + ":";
	ASSERT_EQ(lines[0].rfind(prefix, 0), 0u) << lines[0];
	size_t digits = 0;
	const size_t line = std::stoul(lines[0].substr(prefix.size()), &digits);
	EXPECT_EQ(lines[0].substr(prefix.size() + digits, 2), ": ") << lines[0];
	EXPECT_TRUE(contains(lines[0], " (partial map written)")) << lines[0];
	EXPECT_GT(line, 50u);
	EXPECT_LT(line, 401u);

	const std::string report = reportOf(out);
	ASSERT_TRUE(jsonLooksComplete(report)) << report;
	EXPECT_EQ(jsonBool(report, "partial"), true);
	EXPECT_EQ(
	    jsonString(report, "error")
	        ->rfind(input + ":" + std::to_string(line) + ": ", 0),
	    0u);
	// Lines 2 .. line-1 are whole scans; the cut line is not half-parsed.
	EXPECT_EQ(jsonNumber(report, "scans"), double(line - 2));
	EXPECT_EQ(jsonNumber(report, "warning_count"), 0.0);
	for (const auto& name : outputNames())
		EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
	EXPECT_EQ(scansIn(out + "/annotated.rawlog"), line - 2);

	// gvgmap-eval scores against the reference the cut log still gives,
	// says so (exit 2, "partial" in its JSON) with the same one-line error.
	const std::string eval =
	    std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-eval";
	const std::string json = dir + "/eval.json";
	const auto ev = runShell(
	    shellQuote(eval) + " --map " + shellQuote(out + "/map.gvgmap") +
	        " --reference-log " + shellQuote(input) + " --json " +
	        shellQuote(json),
	    dir);
	EXPECT_EQ(ev.exitCode, 2) << ev.err;
	EXPECT_EQ(
	    splitLines(ev.err),
	    std::vector<std::string>{
	        "gvgmap-eval: " + *jsonString(report, "error") +
	        " (scored against the reference read before it)"});
	const std::string metrics = readText(json);
	EXPECT_EQ(jsonBool(metrics, "partial"), true);
	EXPECT_EQ(jsonString(metrics, "error"), jsonString(report, "error"));
	EXPECT_EQ(jsonNumber(metrics, "scans"), double(line - 2));
}

TEST(GvgmapBuildBadInput, missingInputFileExitsOne)
{
	const std::string dir = freshDir("bad_input_missing");
	const std::string input = dir + "/no such file.rawlog";
	const auto run = buildMap(input, dir + "/out");
	EXPECT_EQ(run.exitCode, 1);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_EQ(lines[0].rfind("gvgmap-build: " + input + ": cannot open", 0), 0u)
	    << lines[0];
	EXPECT_FALSE(fs::exists(dir + "/out/report.json"));
}

TEST(GvgmapBuildBadInput, missingConfigFileExitsOne)
{
	const std::string dir = freshDir("bad_input_missing_config");
	const std::string input = dir + "/tiny.rawlog";
	writeCorridorRawlog(input, 3, [](size_t, auto&, auto&) {});
	const std::string cfg = dir + "/nope.ini";
	const auto run = buildMap(input, dir + "/out", {"--config", cfg});
	EXPECT_EQ(run.exitCode, 1);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_EQ(lines[0], "gvgmap-build: " + cfg + ": cannot open config file");
	EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(GvgmapBuildBadInput, badConfigValueExitsOneWithOneLine)
{
	const std::string dir = freshDir("bad_input_bad_config");
	const std::string input = dir + "/tiny.rawlog";
	writeCorridorRawlog(input, 3, [](size_t, auto&, auto&) {});
	const std::string cfg = dir + "/bad.ini";
	writeText(cfg, "[output]\npng_resolution = -1\n");
	const auto run = buildMap(input, dir + "/out", {"--config", cfg});
	EXPECT_EQ(run.exitCode, 1);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_TRUE(contains(lines[0], "png_resolution")) << lines[0];
}

TEST(GvgmapBuildBadInput, missingArgumentsExitOne)
{
	const std::string dir = freshDir("bad_input_no_args");
	const auto run = runApp({"--out", dir + "/out"}, dir);
	EXPECT_EQ(run.exitCode, 1);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_TRUE(contains(lines[0], "--input")) << lines[0];
}

TEST(GvgmapBuildBadInput, unwritableOutputDirExitsOne)
{
	const std::string dir = freshDir("bad_input_unwritable");
	const std::string input = dir + "/tiny.rawlog";
	writeCorridorRawlog(input, 3, [](size_t, auto&, auto&) {});
	// A folder inside a regular file cannot be created, even by root.
	writeText(dir + "/a-file", "x");
	const std::string out = dir + "/a-file/out";
	const auto run = buildMap(input, out, {}, dir);
	EXPECT_EQ(run.exitCode, 1);
	EXPECT_EQ(run.signal, 0);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_EQ(lines[0].rfind("gvgmap-build: ", 0), 0u) << lines[0];
	EXPECT_TRUE(contains(lines[0], out)) << lines[0];
}

TEST(GvgmapBuildBadInput, readOnlyOutputDirExitsOne)
{
	if (::geteuid() == 0)
		GTEST_SKIP() << "running as root: file permissions are not enforced";
	const std::string dir = freshDir("bad_input_read_only");
	const std::string input = dir + "/tiny.rawlog";
	writeCorridorRawlog(input, 3, [](size_t, auto&, auto&) {});
	const std::string out = dir + "/ro";
	fs::create_directories(out);
	fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
	const auto run = buildMap(input, out);
	fs::permissions(out, fs::perms::owner_all);
	EXPECT_EQ(run.exitCode, 1);
	const auto lines = splitLines(run.err);
	ASSERT_EQ(lines.size(), 1u) << run.err;
	EXPECT_TRUE(contains(lines[0], out)) << lines[0];
}
