/* gvgmap simulator benchmarks, in the office world
 * (share/gvgmap/worlds/office.yaml, 76 walls, 44 landmarks), along its
 * corridor and into its rooms (a fixed set of 200 poses):
 *  - BM_SimLaser_Office: CLaserSimulator::castRanges (segment rasterisation
 *    over the beams) of a 361-beam scan; baseline BM_SimLaserNaive_Office:
 *    the obvious loop, every beam against every wall (ray-segment test);
 *  - BM_Render_Office: CWorldRenderer::render of a 640x480 frame (noise
 *    on); baseline BM_RenderRaycast_Office: per-pixel ray casting of the
 *    same view against every wall, floor and ceiling (depth only, no
 *    texture: a lower bound of what a ray tracer would cost).
 * main() (gvgmap_bench.cpp) prints both ratios. Single-threaded. */
#include <benchmark/benchmark.h>
#include <gvgmap/sim/CLaserSimulator.h>
#include <gvgmap/sim/CWorldRenderer.h>
#include <gvgmap/sim/cameraRig.h>
#include <gvgmap/sim/worldLoader.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <limits>

namespace
{
using namespace gvgmap::sim;

const TWorld& office()
{
	static const TWorld w = loadWorld(
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/office.yaml");
	return w;
}

/** Poses along the corridor (y = 0, both directions) and in the rooms. */
const std::vector<mrpt::math::TPose2D>& poses()
{
	static const std::vector<mrpt::math::TPose2D> p = []
	{
		std::vector<mrpt::math::TPose2D> v;
		for (int i = 0; i < 200; i++)
		{
			const double x = 1 + 28.0 * (i % 100) / 100.0;
			const double y = (i % 7 == 0) ? 3.5 : ((i % 11 == 0) ? -3.5 : 0.0);
			v.push_back(
			    {x, y,
			     i < 100 ? 0.3 * std::sin(i * 0.1)
			             : M_PI + 0.2 * std::cos(i * 0.1)});
		}
		return v;
	}();
	return p;
}

void BM_SimLaser_Office(benchmark::State& state)
{
	const CLaserSimulator sim(office(), TLaserSimOptions());
	std::vector<double> r;
	size_t i = 0;
	for (auto _ : state)
	{
		sim.castRanges(poses()[i++ % poses().size()], r);
		benchmark::DoNotOptimize(r.data());
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimLaser_Office)->Unit(benchmark::kMicrosecond);

void BM_SimLaserNaive_Office(benchmark::State& state)
{
	const auto& walls = office().walls;
	std::vector<double> r(361);
	size_t i = 0;
	for (auto _ : state)
	{
		const auto& p = poses()[i++ % poses().size()];
		for (int k = 0; k < 361; k++)
		{
			const double a = p.phi - M_PI / 2 + k * M_PI / 360;
			const double dx = std::cos(a), dy = std::sin(a);
			double best = std::numeric_limits<double>::infinity();
			for (const auto& w : walls)
			{
				const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
				const double den = dx * ey - dy * ex;
				if (std::abs(den) < 1e-12)
					continue;
				const double qx = w.a.x - p.x, qy = w.a.y - p.y;
				const double t = (qx * ey - qy * ex) / den;  // along the ray
				const double u = (qx * dy - qy * dx) / den;  // along the wall
				if (t > 0 && u >= 0 && u <= 1 && t < best)
					best = t;
			}
			r[k] = best;
		}
		benchmark::DoNotOptimize(r.data());
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimLaserNaive_Office)->Unit(benchmark::kMicrosecond);

mrpt::poses::CPose3D cameraAt(size_t i)
{
	const auto& p = poses()[i % poses().size()];
	TCameraRigOptions rig;
	const mrpt::poses::CPose3D robot{mrpt::poses::CPose2D(p)};
	return robot + cameraPoseOnRobot(
	                   TLaserSimOptions().sensorPose(), rig.nominalTsc(),
	                   0.6 * std::sin(0.05 * i), rig.tilt());
}

void BM_Render_Office(benchmark::State& state)
{
	const CWorldRenderer renderer(office());
	const auto cam = TCameraRigOptions().intrinsics();
	std::mt19937 rng(1);
	TFrameEffects fx;
	size_t i = 0;
	for (auto _ : state)
	{
		auto f = renderer.render(cameraAt(i++), cam, fx, rng);
		benchmark::DoNotOptimize(f.image.getWidth());
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Render_Office)->Unit(benchmark::kMillisecond);

void BM_RenderRaycast_Office(benchmark::State& state)
{
	const TWorld& w = office();
	const auto cam = TCameraRigOptions().intrinsics();
	std::vector<float> depth(cam.ncols * cam.nrows);
	size_t i = 0;
	for (auto _ : state)
	{
		const auto pose = cameraAt(i++);
		const auto R = pose.getRotationMatrix();
		const double ox = pose.x(), oy = pose.y(), oz = pose.z();
		for (uint32_t v = 0; v < cam.nrows; v++)
			for (uint32_t u = 0; u < cam.ncols; u++)
			{
				const double cx = (u - cam.cx()) / cam.fx(),
				             cy = (v - cam.cy()) / cam.fy();
				const double dx = R(0, 0) * cx + R(0, 1) * cy + R(0, 2);
				const double dy = R(1, 0) * cx + R(1, 1) * cy + R(1, 2);
				const double dz = R(2, 0) * cx + R(2, 1) * cy + R(2, 2);
				double best = std::numeric_limits<double>::infinity();
				if (dz < -1e-9)
					best = -oz / dz;  // floor
				if (dz > 1e-9)
					best = (w.ceiling_height - oz) / dz;
				for (const auto& s : w.walls)
				{
					const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
					const double den = dx * ey - dy * ex;
					if (std::abs(den) < 1e-12)
						continue;
					const double qx = s.a.x - ox, qy = s.a.y - oy;
					const double t = (qx * ey - qy * ex) / den;
					const double uu = (qx * dy - qy * dx) / den;
					if (t > 0 && t < best && uu >= 0 && uu <= 1)
					{
						const double z = oz + t * dz;
						if (z >= 0 && z <= s.height)
							best = t;
					}
				}
				depth[v * cam.ncols + u] = static_cast<float>(best);
			}
		benchmark::DoNotOptimize(depth.data());
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderRaycast_Office)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
