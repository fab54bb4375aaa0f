/* gvgmap benchmarks (Google Benchmark 1.7.1): per-scan cost of the
 * segment-based pipeline of Hayet et al. IROS 2002 ("segmentation + wall
 * tracking + GVG update") against the grid-based local Voronoi baseline
 * (gridVoronoi.h: computeLocalGridSkeleton), on two real logs:
 *  - SENA: MRPT's "2006-01ENE-21-SENA_Telecom Faculty_one_loop_only" rawlog
 *    (GVGMAP_SENA_RAWLOG; 225 scans x 361 beams, sensory frames with
 *    odometry increments);
 *  - FR079: GVGMAP_SHARED_DIR/datasets/carmen/freiburg-079-corrected.log.gz
 *    (4791 scans x 360 beams, absolute odometry on every laser line).
 * A missing log makes its benchmarks fail with "... absent".
 *
 * The logs are read once, in main(), the way gvgmap-build reads them (the
 * first laser's label, odometry from increments / odometry observations /
 * CARMEN odometry, "jumps" > max_odometry_jump reset the tracker), then one
 * sequential pass of the pipeline precomputes the inputs of the stage
 * benchmarks. Every benchmark reports the time per scan (one scan per
 * iteration, in log order; items_per_second = scans per second):
 *  - BM_Ours_<log>: CScanProcessor::process + CGvgBuilder::processScan with
 *    the scan's real odometry increment, the builder given the seen space
 *    it checks dead ends and junction exits against, as in gvgmap-build;
 *    that grid's update (COpenSpaceMapper::insertScan) is mapping beside
 *    the GVG, like ICP: paused out of the timing, as gvgmap-build's
 *    report leaves it out, and timed alone by BM_SeenSpace;
 *  - BM_GridBaseline_<log>: computeLocalGridSkeleton() of the scan's valid
 *    returns (robot frame) around the sensor;
 *  - stages of BM_Ours: BM_Filter, BM_Segment, BM_WallTracker (predict +
 *    update), BM_Events (wall events + meet-point hypotheses), BM_LocalGvg,
 *    BM_GvgBuilder (processScan alone, with the seen space, whose update
 *    is paused out: the time includes Google Benchmark's pause/resume
 *    overhead), and BM_SeenSpace (that update alone).
 * The stateful benchmarks (Ours, GvgBuilder) and the baseline run whole
 * passes over the log (a fixed iteration count, at least 1000 scans), every
 * pass from a fresh processor and builder (the restart is not timed), so
 * their time per scan is the mean over the log rather than over its first
 * scans. The stateless stages cycle through the log with the usual
 * automatic iteration count.
 * Counters: nodes (GVG nodes at the end of the last pass), junctions (grid
 * junctions per scan), corridor_valid (fraction of scans with a tracked
 * corridor: wall events and hypotheses need one). BM_Ours also times every
 * scan (std::chrono::steady_clock around process + processScan, wall clock)
 * and reports the median_us and p90_us of the last full pass, and
 * local_gvg_fraction, the fraction of its scans whose local GVG was
 * computed (CScanProcessor skips it when the robot barely moved): most of
 * the time per scan is the local GVG, so the mean hides a bimodal cost.
 * OpenCV runs single-threaded (cv::setNumThreads(1)) like our pipeline: the
 * ratio compares the cost per core.
 *
 * Ratio: this file has its own main() instead of BENCHMARK_MAIN(). Its
 * console reporter remembers the times of every BM_Ours_<log> and
 * BM_GridBaseline_<log> run and, after all benchmarks, prints
 * "ratio baseline/ours (median)" per log: the ratio of the "median"
 * aggregates when --benchmark_repetitions > 1, else of the single runs, in
 * CPU time (less sensitive than wall-clock time to the other jobs of a
 * shared machine) and in real time, with BM_Ours' median_us, p90_us and
 * local_gvg_fraction beside it (their "median" aggregates, else the median
 * over the runs).
 * Output is always the console format (use --benchmark_out=FILE
 * --benchmark_out_format=json for machine-readable results). */
#include <benchmark/benchmark.h>
#include <gvgmap/gvg/CGvgBuilder.h>
#include <gvgmap/gvg/gridVoronoi.h>
#include <gvgmap/gvg/openSpaces.h>
#include <gvgmap/mapping/CScanProcessor.h>
#include <gvgmap/obs/CInputReader.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/system/datetime.h>

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

namespace gvgmap::bench
{
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;

/** One log, loaded once, with the precomputed inputs of the stages. */
struct TLog
{
	std::string name;   //!< "SENA", "FR079"
	std::string error;  //!< non-empty: not usable ("... absent")
	std::vector<mrpt::obs::CObservation2DRangeScan::Ptr> scans;
	std::vector<double> timestamps;  //!< [s]
	std::vector<CPose2D> odometry;   //!< robot pose, odometry frame
	std::vector<CPose2D> increment;  //!< motion since the previous scan
	std::vector<char> jump;          //!< increment > max_odometry_jump: reset
	std::vector<std::optional<mrpt::math::TPose2D>> truth;
	// Outputs of one sequential pass of CScanProcessor (stage inputs).
	std::vector<laser::TFilteredScan> filtered;
	std::vector<laser::TSegmentation> segmentation;
	std::vector<laser::TCorridorEstimate> corridor;
	std::vector<gvg::TLocalGvg> localGvg;
	std::vector<std::vector<TPoint2D>> points;  //!< valid returns, robot frame
	size_t beams = 0;                           //!< of the first scan
	double corridorValid = 0;  //!< fraction of scans with a tracked corridor

	size_t size() const { return scans.size(); }
	/** Whole passes of at least 1000 scans: fixed iteration count of the
	 * stateful benchmarks. */
	benchmark::IterationCount passIterations() const
	{
		const size_t n = std::max<size_t>(size(), 1);
		return static_cast<benchmark::IterationCount>(n * ((1000 + n - 1) / n));
	}
};

mapping::TScanProcessorOptions scanOptions()
{
	return {};
}
gvg::TGvgBuilderOptions builderOptions()
{
	return {};
}

/** Reads the laser scans of `path` with their odometry, as gvgmap-build
 * does (CMapBuilderApp::run). */
void readLog(const std::string& path, TLog& log)
{
	if (!std::filesystem::exists(path))
	{
		log.error = path + " absent";
		return;
	}
	auto reader = obs::openInput(path);
	const double maxJump = builderOptions().max_odometry_jump;
	std::string label;
	CPose2D odo, odoAtLastScan;
	obs::TInputItem it;
	while (reader->next(it))
	{
		obs::accumulateOdometry(it, odo);
		auto scan =
		    std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		        it.obs);
		if (!scan)
			continue;
		if (label.empty())
			label = scan->sensorLabel;
		if (scan->sensorLabel != label)
			continue;
		const bool first = log.scans.empty();
		const CPose2D inc = first ? CPose2D() : odo - odoAtLastScan;
		log.scans.push_back(scan);
		log.timestamps.push_back(mrpt::Clock::toDouble(scan->timestamp));
		log.odometry.push_back(odo);
		log.increment.push_back(inc);
		log.jump.push_back(!first && inc.norm() > maxJump);
		log.truth.emplace_back();
		if (it.hasTruth)
			log.truth.back() = it.truth;
		odoAtLastScan = odo;
	}
	if (reader->partial())
		log.error = path + ": " + reader->error();
	else if (log.scans.empty())
		log.error = path + ": no laser scan";
}

/** One pass of the pipeline over the log: the stage inputs. */
void precompute(TLog& log)
{
	mapping::CScanProcessor proc(scanOptions());
	mapping::TScanResult sr;
	for (size_t i = 0; i < log.size(); i++)
	{
		if (log.jump[i])
			proc.reset();
		proc.process(*log.scans[i], log.increment[i], sr);
		log.filtered.push_back(sr.scan);
		log.segmentation.push_back(sr.segmentation);
		log.corridor.push_back(sr.features.corridor);
		log.localGvg.push_back(sr.localGvg);
		auto& pts = log.points.emplace_back();
		pts.reserve(sr.scan.points.size());
		for (const auto& p : sr.scan.points)
			pts.emplace_back(p.x, p.y);
	}
	log.beams = log.scans.front()->getScanSize();
	log.corridorValid = static_cast<double>(std::count_if(
	                        log.corridor.begin(), log.corridor.end(),
	                        [](const auto& c) { return c.valid; })) /
	                    log.size();
}

TLog loadLog(const std::string& name, const std::string& path)
{
	TLog log;
	log.name = name;
	try
	{
		readLog(path, log);
		if (log.error.empty())
			precompute(log);
	}
	catch (const std::exception& e)
	{
		log.error = obs::firstLine(e.what());
	}
	if (!log.error.empty())
		log.scans.clear();
	return log;
}

/** False (and the benchmark fails with the reason) when the log is not
 * usable. */
bool usable(benchmark::State& state, const TLog& log)
{
	if (!log.error.empty())
	{
		state.SkipWithError(log.error.c_str());
		return false;
	}
	state.SetLabel(
	    std::to_string(log.size()) + " scans x " + std::to_string(log.beams) +
	    " beams");
	return true;
}

void finish(benchmark::State& state)
{
	state.SetItemsProcessed(state.iterations());
}

// --- The whole per-scan pipeline and the grid baseline -------------------

/** The q-quantile (0..1) of v, interpolating between ranks; 0 if empty. */
double quantile(std::vector<double> v, double q)
{
	if (v.empty())
		return 0;
	std::sort(v.begin(), v.end());
	const double r = q * static_cast<double>(v.size() - 1);
	const size_t lo = static_cast<size_t>(std::floor(r));
	const size_t hi = std::min(lo + 1, v.size() - 1);
	return v[lo] + (v[hi] - v[lo]) * (r - static_cast<double>(lo));
}

void BM_Ours(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	std::optional<mapping::CScanProcessor> proc;
	std::optional<gvg::CGvgBuilder> builder;
	std::optional<gvg::COpenSpaceMapper> seen;
	mapping::TScanResult sr;
	size_t i = 0;
	// Time [us] and local GVG flag of every scan of the current pass, and
	// of the last full one (all passes are the same work: the last is as
	// good as any, and warmed up).
	std::vector<double> passTimes, lastTimes;
	std::vector<char> passGvg, lastGvg;
	passTimes.reserve(log->size());
	passGvg.reserve(log->size());
	for (auto _ : state)
	{
		if (i == log->size() || !proc)
		{
			state.PauseTiming();
			if (i == log->size())
			{
				lastTimes.swap(passTimes);
				lastGvg.swap(passGvg);
			}
			passTimes.clear();
			passGvg.clear();
			proc.emplace(scanOptions());
			builder.emplace(builderOptions());
			seen.emplace();
			builder->setSeenSpace(&*seen);
			i = 0;
			state.ResumeTiming();
		}
		const auto t0 = std::chrono::steady_clock::now();
		if (log->jump[i])
			proc->reset();
		proc->process(*log->scans[i], log->increment[i], sr);
		gvg::TBuilderInput in;
		in.timestamp = log->timestamps[i];
		in.odometry = log->odometry[i];
		in.localGvg = &sr.localGvg;
		in.corridor = &sr.features.corridor;
		in.truth = log->truth[i];
		builder->processScan(in);
		benchmark::ClobberMemory();
		const auto t1 = std::chrono::steady_clock::now();
		// The seen-space grid is mapping beside the GVG, like ICP: not
		// timed, as in gvgmap-build's report (its own benchmark,
		// BM_SeenSpace).
		state.PauseTiming();
		seen->insertScan(*log->scans[i], log->odometry[i].asTPose());
		state.ResumeTiming();
		passTimes.push_back(
		    std::chrono::duration<double, std::micro>(t1 - t0).count());
		passGvg.push_back(sr.localGvgComputed);
		i++;
	}
	finish(state);
	state.counters["nodes"] =
	    static_cast<double>(builder ? builder->graph().nodes.size() : 0);
	if (i == log->size() || lastTimes.empty())  // else a partial pass
	{
		lastTimes.swap(passTimes);
		lastGvg.swap(passGvg);
	}
	state.counters["median_us"] = quantile(lastTimes, 0.5);
	state.counters["p90_us"] = quantile(lastTimes, 0.9);
	state.counters["local_gvg_fraction"] =
	    lastGvg.empty() ? 0.0
	                    : static_cast<double>(std::count(
	                          lastGvg.begin(), lastGvg.end(), char(1))) /
	                          lastGvg.size();
}

void BM_GridBaseline(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	const gvg::TGridSkeletonOptions opts;
	size_t i = 0, junctions = 0;
	for (auto _ : state)
	{
		if (i == log->size())
			i = 0;
		const auto& f = log->filtered[i];
		const auto sk = gvg::computeLocalGridSkeleton(
		    log->points[i], opts, TPoint2D(f.sensorX, f.sensorY));
		junctions += sk.junctions.size();
		benchmark::DoNotOptimize(junctions);
		i++;
	}
	finish(state);
	state.counters["junctions"] = benchmark::Counter(
	    static_cast<double>(junctions), benchmark::Counter::kAvgIterations);
}

// --- Stages of BM_Ours ----------------------------------------------------

void BM_Filter(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	const auto opts = scanOptions().filter;
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size())
			i = 0;
		auto f = laser::filterScan(*log->scans[i], opts);
		benchmark::DoNotOptimize(f.points.data());
		i++;
	}
	finish(state);
}

void BM_Segment(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	const auto opts = scanOptions().segmentation;
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size())
			i = 0;
		auto s = laser::segmentScan(log->filtered[i], opts);
		benchmark::DoNotOptimize(s.segments.data());
		i++;
	}
	finish(state);
}

void BM_WallTracker(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	laser::CWallTracker tracker(scanOptions().walls);
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size())
		{
			tracker.reset();  // a new pass over the log
			i = 0;
		}
		if (log->jump[i])
			tracker.reset();
		tracker.predict(log->increment[i]);
		benchmark::DoNotOptimize(tracker.update(log->segmentation[i].segments));
		i++;
	}
	finish(state);
	state.counters["corridor_valid"] = log->corridorValid;
}

void BM_Events(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	const auto opts = scanOptions();
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size())
			i = 0;
		const auto& segs = log->segmentation[i].segments;
		const auto ev =
		    laser::detectWallEvents(segs, log->corridor[i], opts.events);
		auto hyp = laser::generateHypotheses(
		    segs, log->corridor[i], ev, opts.hypotheses);
		benchmark::DoNotOptimize(hyp.data());
		i++;
	}
	finish(state);
	state.counters["corridor_valid"] = log->corridorValid;
}

void BM_LocalGvg(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	const auto opts = scanOptions().localGvg;
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size())
			i = 0;
		auto g =
		    gvg::computeLocalGvg(log->filtered[i], log->segmentation[i], opts);
		benchmark::DoNotOptimize(g.meetPoints.data());
		i++;
	}
	finish(state);
}

void BM_SeenSpace(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	std::optional<gvg::COpenSpaceMapper> seen;
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size() || !seen)
		{
			state.PauseTiming();
			seen.emplace();
			i = 0;
			state.ResumeTiming();
		}
		seen->insertScan(*log->scans[i], log->odometry[i].asTPose());
		benchmark::ClobberMemory();
		i++;
	}
	finish(state);
}

void BM_GvgBuilder(benchmark::State& state, const TLog* log)
{
	if (!usable(state, *log))
		return;
	std::optional<gvg::CGvgBuilder> builder;
	std::optional<gvg::COpenSpaceMapper> seen;
	size_t i = 0;
	for (auto _ : state)
	{
		if (i == log->size() || !builder)
		{
			state.PauseTiming();
			builder.emplace(builderOptions());
			seen.emplace();
			builder->setSeenSpace(&*seen);
			i = 0;
			state.ResumeTiming();
		}
		gvg::TBuilderInput in;
		in.timestamp = log->timestamps[i];
		in.odometry = log->odometry[i];
		in.localGvg = &log->localGvg[i];
		in.corridor = &log->corridor[i];
		in.truth = log->truth[i];
		builder->processScan(in);
		benchmark::ClobberMemory();
		state.PauseTiming();
		seen->insertScan(*log->scans[i], log->odometry[i].asTPose());
		state.ResumeTiming();
		i++;
	}
	finish(state);
}

// --- Ratio ----------------------------------------------------------------

double toMicroseconds(double t, benchmark::TimeUnit u)
{
	switch (u)
	{
		case benchmark::kNanosecond:
			return t * 1e-3;
		case benchmark::kMicrosecond:
			return t;
		case benchmark::kMillisecond:
			return t * 1e3;
		case benchmark::kSecond:
			return t * 1e6;
	}
	return t;
}

/** Time per scan [us]: CPU time of the process (OpenCV single-threaded,
 * so that of the benchmark's thread; robust to other jobs on the machine)
 * and wall-clock time. */
struct TPerScan
{
	double cpu = 0, real = 0;
};

/** The console reporter, remembering the time per iteration of every run
 * to print the ratios at the end. */
class CRatioReporter : public benchmark::ConsoleReporter
{
public:
	using benchmark::ConsoleReporter::ConsoleReporter;

	void ReportRuns(const std::vector<Run>& runs) override
	{
		for (const auto& r : runs)
		{
			if (r.error_occurred)
				continue;
			const TPerScan t{
			    toMicroseconds(r.GetAdjustedCPUTime(), r.time_unit),
			    toMicroseconds(r.GetAdjustedRealTime(), r.time_unit)};
			auto& times = m_times[r.run_name.function_name];
			TCounters c;
			for (const auto& [name, counter] : r.counters)
				c[name] = counter.value;
			if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
			{
				times.median = t;
				times.medianCounters = c;
			}
			else if (r.run_type == Run::RT_Iteration)
			{
				times.runs.push_back(t);
				times.runCounters.push_back(c);
			}
		}
		benchmark::ConsoleReporter::ReportRuns(runs);
	}

	/** Median time of a benchmark: its "median" aggregate, else the median
	 * of its runs (CPU and real time separately); nullopt when it did not
	 * run. */
	std::optional<TPerScan> median(const std::string& name) const
	{
		const auto it = m_times.find(name);
		if (it == m_times.end())
			return std::nullopt;
		if (it->second.median)
			return it->second.median;
		const auto& runs = it->second.runs;
		if (runs.empty())
			return std::nullopt;
		auto med = [&](double TPerScan::*field)
		{
			std::vector<double> v;
			for (const auto& r : runs)
				v.push_back(r.*field);
			std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
			return v[v.size() / 2];
		};
		return TPerScan{med(&TPerScan::cpu), med(&TPerScan::real)};
	}

	/** Median of a user counter of a benchmark, like median(); nullopt
	 * when it did not run or has no such counter. */
	std::optional<double> medianCounter(
	    const std::string& name, const std::string& counter) const
	{
		const auto it = m_times.find(name);
		if (it == m_times.end())
			return std::nullopt;
		const auto& t = it->second;
		if (t.median)
		{
			const auto c = t.medianCounters.find(counter);
			if (c == t.medianCounters.end())
				return std::nullopt;
			return c->second;
		}
		std::vector<double> v;
		for (const auto& run : t.runCounters)
			if (const auto c = run.find(counter); c != run.end())
				v.push_back(c->second);
		if (v.empty())
			return std::nullopt;
		std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
		return v[v.size() / 2];
	}

private:
	using TCounters = std::map<std::string, double>;
	struct TTimes
	{
		std::optional<TPerScan> median;
		std::vector<TPerScan> runs;
		TCounters medianCounters;  //!< of the "median" aggregate
		std::vector<TCounters> runCounters;
	};
	std::map<std::string, TTimes> m_times;
};

void registerAll(const std::vector<TLog>& logs)
{
	using Fn = void (*)(benchmark::State&, const TLog*);
	auto add =
	    [](const std::string& name, Fn fn, const TLog& log, bool wholePasses)
	{
		auto* b =
		    benchmark::RegisterBenchmark((name + log.name).c_str(), fn, &log);
		b->Unit(benchmark::kMicrosecond);
		if (!log.error.empty())
			b->Iterations(1);
		else if (wholePasses)
			b->Iterations(log.passIterations());
	};
	// Each ratio's two terms run one after the other (less load drift).
	for (const auto& log : logs)
	{
		add("BM_Ours_", &BM_Ours, log, true);
		add("BM_GridBaseline_", &BM_GridBaseline, log, true);
	}
	const std::pair<const char*, Fn> stages[] = {
	    {"BM_Filter_", &BM_Filter},           {"BM_Segment_", &BM_Segment},
	    {"BM_WallTracker_", &BM_WallTracker}, {"BM_Events_", &BM_Events},
	    {"BM_LocalGvg_", &BM_LocalGvg},
	};
	for (const auto& [name, fn] : stages)
		for (const auto& log : logs)
			add(name, fn, log, false);
	for (const auto& log : logs)
		add("BM_GvgBuilder_", &BM_GvgBuilder, log, true);
	for (const auto& log : logs)
		add("BM_SeenSpace_", &BM_SeenSpace, log, true);
}

}  // namespace gvgmap::bench

int main(int argc, char** argv)
{
	using namespace gvgmap::bench;
	benchmark::Initialize(&argc, argv);
	if (benchmark::ReportUnrecognizedArguments(argc, argv))
		return 1;
	cv::setNumThreads(1);

	const std::vector<TLog> logs{
	    loadLog("SENA", GVGMAP_SENA_RAWLOG),
	    loadLog(
	        "FR079", GVGMAP_SHARED_DIR
	        "/datasets/carmen/freiburg-079-corrected.log.gz")};
	registerAll(logs);

	const bool color = isatty(fileno(stdout));
	CRatioReporter reporter(
	    color ? benchmark::ConsoleReporter::OO_Color
	          : benchmark::ConsoleReporter::OO_None);
	benchmark::RunSpecifiedBenchmarks(&reporter);

	// The ratio of each log whose two benchmarks ran (see the file header).
	bool header = false;
	for (const auto& log : logs)
	{
		const auto ours = reporter.median("BM_Ours_" + log.name);
		const auto grid = reporter.median("BM_GridBaseline_" + log.name);
		if (!ours || !grid || ours->cpu <= 0 || ours->real <= 0)
			continue;
		if (!header)
			std::cout << "\nratio baseline/ours (median), time per scan:\n";
		header = true;
		char line[200];
		std::snprintf(
		    line, sizeof(line),
		    "  %s: %.1f cpu (grid %.1f us / ours %.1f us), %.1f real "
		    "(%.1f us / %.1f us)\n",
		    log.name.c_str(), grid->cpu / ours->cpu, grid->cpu, ours->cpu,
		    grid->real / ours->real, grid->real, ours->real);
		std::cout << line;
		const std::string oursName = "BM_Ours_" + log.name;
		const auto med = reporter.medianCounter(oursName, "median_us");
		const auto p90 = reporter.medianCounter(oursName, "p90_us");
		const auto frac =
		    reporter.medianCounter(oursName, "local_gvg_fraction");
		if (med && p90 && frac)
		{
			std::snprintf(
			    line, sizeof(line),
			    "    ours per scan (wall clock, last pass): median %.1f us, "
			    "p90 %.1f us; local GVG on %.0f%% of the scans\n",
			    *med, *p90, 100 * *frac);
			std::cout << line;
		}
	}
	// The simulator's ratios (sim_bench.cpp).
	const std::pair<const char*, const char*> simPairs[] = {
	    {"BM_SimLaser_Office", "BM_SimLaserNaive_Office"},
	    {"BM_Render_Office", "BM_RenderRaycast_Office"}};
	for (const auto& [oursName, baseName] : simPairs)
	{
		const auto ours = reporter.median(oursName);
		const auto base = reporter.median(baseName);
		if (!ours || !base || ours->cpu <= 0)
			continue;
		std::printf(
		    "ratio %s / %s (median cpu): %.1f (%.3g us / %.3g us)\n", baseName,
		    oursName, base->cpu / ours->cpu, base->cpu, ours->cpu);
	}
	benchmark::Shutdown();
	return 0;
}
