/* gvgmap exploration speed: a whole gvgmap-explore run (runExploration:
 * simulation, CGvgExplorer, ground truth, outputs) on the crossing world,
 * laser only and with the camera at 5 Hz. The baseline is simulated real
 * time itself: the counter realtime_factor = simulated seconds per wall
 * second (targets: >= 100 laser only, >= 5 with the camera). */
#include <benchmark/benchmark.h>
#include <gvgmap/sim/exploreRun.h>
#include <gvgmap/sim/worldLoader.h>
#include <mrpt/system/CTicTac.h>

#include <filesystem>

namespace
{
using namespace gvgmap::sim;

void runOnce(benchmark::State& state, bool camera)
{
	const TWorld w = loadWorld(
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/crossing.yaml");
	TSimOptions o;
	o.camera_enabled = camera;
	const std::string dir = (std::filesystem::temp_directory_path() /
	                         (camera ? "gvgmap_bench_cam" : "gvgmap_bench"))
	                            .string();
	double sim = 0, wall = 0;
	for (auto _ : state)
	{
		mrpt::system::CTicTac t;
		const auto r = runExploration(
		    w, o, gvgmap::gvg::TExplorerOptions(), {-8, 0, 0},
		    camera ? 40 : 600, dir);
		wall += t.Tac();
		sim += r.simTime;
	}
	state.counters["realtime_factor"] = sim / wall;
	state.counters["sim_s"] = sim / state.iterations();
}
void BM_ExploreLaserOnly_Crossing(benchmark::State& s)
{
	runOnce(s, false);
}
void BM_ExploreWithCamera_Crossing(benchmark::State& s)
{
	runOnce(s, true);
}
BENCHMARK(BM_ExploreLaserOnly_Crossing)
    ->Unit(benchmark::kSecond)
    ->Iterations(3);
BENCHMARK(BM_ExploreWithCamera_Crossing)
    ->Unit(benchmark::kSecond)
    ->Iterations(2);
}  // namespace
