#include <gvgmap/sim/CWorldRenderer.h>
#include <gvgmap/sim/textures.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace gvgmap::sim
{
namespace
{
using V3 = std::array<double, 3>;

inline V3 sub(const V3& a, const V3& b)
{
	return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline V3 add(const V3& a, const V3& b)
{
	return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline V3 scale(const V3& a, double k)
{
	return {a[0] * k, a[1] * k, a[2] * k};
}
inline double dot(const V3& a, const V3& b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline V3 cross(const V3& a, const V3& b)
{
	return {
	    a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
	    a[0] * b[1] - a[1] * b[0]};
}
inline V3 rot(const double R[9], const V3& v)
{
	return {
	    R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
	    R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
	    R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

uint32_t fnv1a(const void* data, size_t n, uint32_t h = 2166136261u)
{
	const auto* p = static_cast<const uint8_t*>(data);
	for (size_t i = 0; i < n; i++)
	{
		h ^= p[i];
		h *= 16777619u;
	}
	return h;
}

bool anyDistortion(const std::array<double, 8>& d)
{
	return std::any_of(d.begin(), d.end(), [](double v) { return v != 0; });
}

/** OpenCV's plumb_bob + rational model on normalised coordinates. */
inline void distortNormalised(
    const std::array<double, 8>& d, double x, double y, double& xd, double& yd)
{
	const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
	const double radial = (1 + d[0] * r2 + d[1] * r4 + d[4] * r6) /
	                      (1 + d[5] * r2 + d[6] * r4 + d[7] * r6);
	xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
	yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
}

/** Inverse of distortNormalised by Newton's method; false when it does not
 * converge or lands past the fold of the model (not imaged). */
bool undistortNormalised(
    const std::array<double, 8>& d, double xd, double yd, double& x, double& y)
{
	x = xd, y = yd;
	const double h = 1e-7;
	for (int it = 0; it < 40; it++)
	{
		double fx, fy, fxx, fyx, fxy, fyy;
		distortNormalised(d, x, y, fx, fy);
		const double ex = fx - xd, ey = fy - yd;
		distortNormalised(d, x + h, y, fxx, fyx);
		distortNormalised(d, x, y + h, fxy, fyy);
		const double j00 = (fxx - fx) / h, j10 = (fyx - fy) / h;
		const double j01 = (fxy - fx) / h, j11 = (fyy - fy) / h;
		const double det = j00 * j11 - j01 * j10;
		if (!(det > 1e-6))
			return false;
		if (ex * ex + ey * ey < 1e-24)
			return true;
		x -= (j11 * ex - j01 * ey) / det;
		y -= (-j10 * ex + j00 * ey) / det;
		if (!std::isfinite(x) || !std::isfinite(y) || x * x + y * y > 100)
			return false;
	}
	double fx, fy;
	distortNormalised(d, x, y, fx, fy);
	return (fx - xd) * (fx - xd) + (fy - yd) * (fy - yd) < 1e-16;
}

/** 4096 equiprobable quantiles of N(0, 1), rescaled to unit variance:
 * noise costs a table look-up per channel instead of a Box-Muller. */
const std::array<float, 4096>& gaussianTable()
{
	static const std::array<float, 4096> table = []
	{
		std::array<float, 4096> t{};
		double var = 0;
		for (size_t k = 0; k < t.size(); k++)
		{
			const double p = (k + 0.5) / t.size();
			double lo = -10, hi = 10;  // bisection on Phi(z) = p
			for (int it = 0; it < 80; it++)
			{
				const double mid = 0.5 * (lo + hi);
				if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p)
					lo = mid;
				else
					hi = mid;
			}
			t[k] = static_cast<float>(0.5 * (lo + hi));
			var += t[k] * t[k];
		}
		const double s = 1 / std::sqrt(var / t.size());
		for (auto& v : t)
			v = static_cast<float>(v * s);
		return t;
	}();
	return table;
}

inline uint64_t splitmix(uint64_t& s)
{
	uint64_t z = (s += 0x9E3779B97F4A7C15ull);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	return z ^ (z >> 31);
}

/** Additive Gaussian noise on every byte; 5 draws per 64-bit number. */
void addNoise(cv::Mat& img, double stdev, uint64_t seed)
{
	const auto& g = gaussianTable();
	std::array<int16_t, 4096> tab;
	for (size_t k = 0; k < tab.size(); k++)
		tab[k] = static_cast<int16_t>(
		    std::lround(std::clamp(stdev * g[k], -32000.0, 32000.0)));
	uint64_t s = seed;
	for (int r = 0; r < img.rows; r++)
	{
		uint8_t* p = img.ptr<uint8_t>(r);
		const int n = img.cols * img.channels();
		int i = 0;
		while (i < n)
		{
			uint64_t bits = splitmix(s);
			for (int k = 0; k < 5 && i < n; k++, i++, bits >>= 12)
			{
				const int v = p[i] + tab[bits & 4095];
				p[i] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
			}
		}
	}
}

inline int mipLevel(double rho2, int maxLevel)
{
	// round(log2(rho)) = floor(log2(2 rho^2) / 2), from the float exponent
	const float r = static_cast<float>(2 * rho2);
	uint32_t bits;
	std::memcpy(&bits, &r, 4);
	const int e = static_cast<int>((bits >> 23) & 0xff) - 127;
	const int l = e >> 1;
	return l < 0 ? 0 : (l > maxLevel ? maxLevel : l);
}

}  // namespace

struct CWorldRenderer::TFrameGeom
{
	double Rt[9];           //!< world -> camera rotation
	V3 t;                   //!< camera position in the world
	double fx, fy, cx, cy;  //!< canvas intrinsics
	int W, H;               //!< canvas size
};

uint32_t CWorldRenderer::textureSeed(size_t wallIndex)
{
	// byte by byte, little-endian: the same seed on every platform
	uint8_t bytes[8];
	for (int k = 0; k < 8; k++)
		bytes[k] =
		    static_cast<uint8_t>(static_cast<uint64_t>(wallIndex) >> (8 * k));
	return fnv1a(bytes, sizeof(bytes), fnv1a("wall", 4));
}

uint32_t CWorldRenderer::textureSeed(const std::string& landmarkId)
{
	return fnv1a(landmarkId.data(), landmarkId.size(), fnv1a("landmark", 8));
}

CWorldRenderer::CWorldRenderer(const TWorld& world, int textureSize)
    : m_lighting(world.lighting)
{
	if (textureSize < 16 || (textureSize & (textureSize - 1)) != 0)
		throw std::invalid_argument(
		    "CWorldRenderer: texture size must be a power of two >= 16");
	const double S = textureSize;
	CTextureLibrary lib(textureSize);
	std::map<std::tuple<std::string, uint32_t, uint8_t, uint8_t, uint8_t>, int>
	    known;
	auto textureOf = [&](const TSurfaceLook& look, uint32_t seed)
	{
		const auto key = std::make_tuple(
		    look.texture, seed, look.color.R, look.color.G, look.color.B);
		const auto it = known.find(key);
		if (it != known.end())
			return it->second;
		const cv::Mat& raw = lib.get(look.texture, seed);
		TTexture tex;
		cv::Mat tinted;
		cv::multiply(
		    raw,
		    cv::Scalar(look.color.B, look.color.G, look.color.R) * (1 / 255.0),
		    tinted);
		tex.mats.push_back(tinted);
		while (tex.mats.back().cols > 1)
		{
			cv::Mat half;
			const cv::Mat& prev = tex.mats.back();
			cv::resize(
			    prev, half, cv::Size(prev.cols / 2, prev.rows / 2), 0, 0,
			    cv::INTER_AREA);
			tex.mats.push_back(half);
		}
		for (const auto& m : tex.mats)
			tex.levels.push_back({m.ptr<uint8_t>(0), m.cols, m.step[0]});
		m_textures.push_back(std::move(tex));
		known.emplace(key, static_cast<int>(m_textures.size() - 1));
		return static_cast<int>(m_textures.size() - 1);
	};
	auto finish = [&](TQuad& q, const TSurfaceLook& look, uint32_t seed)
	{
		// light = 1 + gradient * dot(P_xy, dir), affine in (s, t)
		const double g = m_lighting.gradient;
		const double dx = m_lighting.gradient_direction.x,
		             dy = m_lighting.gradient_direction.y;
		q.l0 = 1 + g * (q.O[0] * dx + q.O[1] * dy);
		q.ls = g * (q.U[0] * dx + q.U[1] * dy);
		q.lt = g * (q.V[0] * dx + q.V[1] * dy);
		q.tex = textureOf(look, seed);
		m_quads.push_back(q);
	};
	auto tile = [&](const TSurfaceLook& look)
	{ return look.scale > 0 ? S / look.scale : S; };

	// Walls: top edge at O, V pointing down, tiles aligned on the floor.
	for (size_t i = 0; i < world.walls.size(); i++)
	{
		const auto& w = world.walls[i];
		const double dx = w.b.x - w.a.x, dy = w.b.y - w.a.y;
		const double len = std::hypot(dx, dy);
		if (len < 1e-9 || !(w.height > 0))
			continue;
		TQuad q;
		q.O = {w.a.x, w.a.y, w.height};
		q.U = {dx, dy, 0};
		q.V = {0, 0, -w.height};
		q.su = len * tile(w.look);
		q.sv = w.height * tile(w.look);
		q.y0 = std::ceil(q.sv / S) * S - q.sv;
		// Four variants per look: memory stays bounded on grid worlds with
		// thousands of wall pieces.
		finish(q, w.look, textureSeed(i % 4));
	}

	// Floor and ceiling over the bounds (+1 m), also trusting the walls in
	// case updateBounds() was not called.
	double x0 = world.min_corner.x, y0 = world.min_corner.y;
	double x1 = world.max_corner.x, y1 = world.max_corner.y;
	if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) ||
	    !std::isfinite(y1) || x0 > x1 || y0 > y1)
		x0 = y0 = x1 = y1 = 0;
	for (const auto& w : world.walls)
		for (const auto& p : {w.a, w.b})
		{
			x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
			x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
		}
	x0 -= 1, y0 -= 1, x1 += 1, y1 += 1;
	for (int k = 0; k < 2; k++)
	{
		const TSurfaceLook& look = k == 0 ? world.floor : world.ceiling;
		const double z = k == 0 ? 0.0 : world.ceiling_height;
		TQuad q;
		q.O = {x0, y1, z};
		q.U = {x1 - x0, 0, 0};
		q.V = {0, y0 - y1, 0};
		q.su = (x1 - x0) * tile(look);
		q.sv = (y1 - y0) * tile(look);
		q.background = true;
		finish(q, look, k == 0 ? 0xF1002u : 0xCE11u);
	}

	// Landmarks: pushed 3 mm into the free side, texture stretched once.
	if (world.landmarks.size() > 65534)
		throw std::invalid_argument("CWorldRenderer: too many landmarks");
	for (size_t k = 0; k < world.landmarks.size(); k++)
	{
		const auto& lm = world.landmarks[k];
		const auto c = lm.corners();
		m_landmarks.push_back({lm.id, c});
		const auto n = lm.normal();
		const V3 push = {0.003 * n.x, 0.003 * n.y, 0};
		const V3 tl = {c[3].x, c[3].y, c[3].z}, tr = {c[2].x, c[2].y, c[2].z};
		const V3 bl = {c[0].x, c[0].y, c[0].z};
		TQuad q;
		q.O = add(tl, push);
		q.U = sub(tr, tl);
		q.V = sub(bl, tl);
		q.su = q.sv = S;
		q.tiled = false;
		q.frontOnly = true;
		q.id = static_cast<uint16_t>(k + 1);
		finish(q, lm.look, textureSeed(lm.id));
	}
}

bool CWorldRenderer::projectPoint(
    const mrpt::poses::CPose3D& pose, const mrpt::img::TCamera& cam,
    const mrpt::math::TPoint3D& p, mrpt::img::TPixelCoordf& pixel)
{
	double X, Y, Z;
	pose.inverseComposePoint(p.x, p.y, p.z, X, Y, Z);
	if (!(Z > kNearPlane))
		return false;
	double x = X / Z, y = Y / Z;
	if (anyDistortion(cam.dist))
		distortNormalised(cam.dist, X / Z, Y / Z, x, y);
	pixel.x = static_cast<float>(cam.fx() * x + cam.cx());
	pixel.y = static_cast<float>(cam.fy() * y + cam.cy());
	return true;
}

void CWorldRenderer::updateCameraCache(const mrpt::img::TCamera& cam) const
{
	const std::array<double, 4> K = {cam.fx(), cam.fy(), cam.cx(), cam.cy()};
	if (m_cam.valid && m_cam.ncols == cam.ncols && m_cam.nrows == cam.nrows &&
	    m_cam.K == K && m_cam.dist == cam.dist)
		return;
	if (cam.ncols == 0 || cam.nrows == 0 || cam.ncols > 16384 ||
	    cam.nrows > 16384)
		throw std::invalid_argument("CWorldRenderer: bad camera resolution");
	if (!(K[0] > 0) || !(K[1] > 0))
		throw std::invalid_argument("CWorldRenderer: focal length must be > 0");
	const bool distorted = anyDistortion(cam.dist);
	if (distorted &&
	    cam.distortion == mrpt::img::DistortionModel::kannala_brandt)
		throw std::invalid_argument(
		    "CWorldRenderer: kannala_brandt distortion is not supported");

	TCameraCache c;
	c.ncols = cam.ncols, c.nrows = cam.nrows, c.K = K, c.dist = cam.dist;
	c.distorted = distorted;
	const int W = static_cast<int>(cam.ncols), H = static_cast<int>(cam.nrows);
	if (!distorted)
	{
		c.canvasW = W, c.canvasH = H;
		c.valid = true;
		m_cam = std::move(c);
		return;
	}
	// Where each output (distorted) pixel looks in the ideal image.
	cv::Mat1f mx(H, W), my(H, W);
	double minx = 1e30, miny = 1e30, maxx = -1e30, maxy = -1e30;
	for (int v = 0; v < H; v++)
		for (int u = 0; u < W; u++)
		{
			double x, y;
			if (!undistortNormalised(
			        c.dist, (u - K[2]) / K[0], (v - K[3]) / K[1], x, y))
			{
				mx(v, u) = my(v, u) = std::numeric_limits<float>::quiet_NaN();
				continue;
			}
			const double ui = K[0] * x + K[2], vi = K[1] * y + K[3];
			mx(v, u) = static_cast<float>(ui),
			      my(v, u) = static_cast<float>(vi);
			minx = std::min(minx, ui), maxx = std::max(maxx, ui);
			miny = std::min(miny, vi), maxy = std::max(maxy, vi);
		}
	if (minx > maxx)
		minx = maxx = miny = maxy = 0;
	// Canvas: the bounding box (2 px margin for bilinear), at most twice the
	// image in each direction.
	minx = std::max(minx, -0.5 * W), maxx = std::min(maxx, 1.5 * W);
	miny = std::max(miny, -0.5 * H), maxy = std::min(maxy, 1.5 * H);
	c.ox = 2 - std::floor(minx), c.oy = 2 - std::floor(miny);
	c.canvasW = static_cast<int>(std::ceil(maxx) + c.ox) + 3;
	c.canvasH = static_cast<int>(std::ceil(maxy) + c.oy) + 3;
	for (int v = 0; v < H; v++)
		for (int u = 0; u < W; u++)
		{
			float& a = mx(v, u);
			float& b = my(v, u);
			if (std::isnan(a) || a + c.ox < 0 || b + c.oy < 0 ||
			    a + c.ox > c.canvasW - 1 || b + c.oy > c.canvasH - 1)
				a = b = -100;  // samples black
			else
				a += static_cast<float>(c.ox), b += static_cast<float>(c.oy);
		}
	// Which canvas pixels end up in the image (for visible fractions).
	c.inside = cv::Mat1b(c.canvasH, c.canvasW, uint8_t(0));
	for (int j = 0; j < c.canvasH; j++)
		for (int i = 0; i < c.canvasW; i++)
		{
			double xd, yd;
			distortNormalised(
			    c.dist, (i - c.ox - K[2]) / K[0], (j - c.oy - K[3]) / K[1], xd,
			    yd);
			const double ud = K[0] * xd + K[2], vd = K[1] * yd + K[3];
			if (!(ud >= -0.5 && ud < W - 0.5 && vd >= -0.5 && vd < H - 0.5))
				continue;
			// reject the far side of the model's fold: the round trip must
			// come back here
			const int uu = static_cast<int>(std::lround(ud));
			const int vv = static_cast<int>(std::lround(vd));
			if (std::abs(mx(vv, uu) - i) < 3 && std::abs(my(vv, uu) - j) < 3)
				c.inside(j, i) = 1;
		}
	cv::convertMaps(mx, my, c.map1, c.map2, CV_16SC2);
	c.valid = true;
	m_cam = std::move(c);
}

namespace
{
struct TSpanParams
{
	const double* h;  //!< 3x3 row-major: (s/Z, t/Z, 1/Z) = h (u, v, 1)
	double su, sv, x0, y0;
	double l0, ls, lt;
	uint16_t id;
	const void* levels;
	int maxLevel;
};
}  // namespace

template <bool Tiled, bool Light, typename LEVEL>
static void fillRow(
    const TSpanParams& p, int j, int i0, int i1, float* depth,
    cv::Vec3b* albedo, uint16_t* ids, float* light)
{
	const double* h = p.h;
	const auto* levels = static_cast<const LEVEL*>(p.levels);
	double a = h[0] * i0 + h[1] * j + h[2];
	double b = h[3] * i0 + h[4] * j + h[5];
	double c = h[6] * i0 + h[7] * j + h[8];
	const double su = p.su, sv = p.sv;
	for (int i = i0; i <= i1; i++, a += h[0], b += h[3], c += h[6])
	{
		if (!(c > depth[i]))
			continue;
		const double iz = 1 / c;
		const double s = a * iz, t = b * iz;
		// texel footprint of the pixel, for the mip level
		const double dxu = su * (h[0] - s * h[6]), dyu = sv * (h[3] - t * h[6]);
		const double dxv = su * (h[1] - s * h[7]), dyv = sv * (h[4] - t * h[7]);
		const double rho2 =
		    std::max(dxu * dxu + dyu * dyu, dxv * dxv + dyv * dyv) * iz * iz;
		const int L = mipLevel(rho2, p.maxLevel);
		const LEVEL& lv = levels[L];
		int tx = static_cast<int>(s * su + p.x0) >> L;
		int ty = static_cast<int>(t * sv + p.y0) >> L;
		if (Tiled)
		{
			tx &= lv.size - 1;
			ty &= lv.size - 1;
		}
		else
		{
			tx = tx < 0 ? 0 : (tx >= lv.size ? lv.size - 1 : tx);
			ty = ty < 0 ? 0 : (ty >= lv.size ? lv.size - 1 : ty);
		}
		const uint8_t* texel = lv.data + ty * lv.step + 3 * tx;
		albedo[i] = cv::Vec3b(texel[0], texel[1], texel[2]);
		depth[i] = static_cast<float>(c);
		ids[i] = p.id;
		if (Light)
		{
			const double l = p.l0 + p.ls * s + p.lt * t;
			light[i] = static_cast<float>(l < 0.2 ? 0.2 : (l > 2 ? 2 : l));
		}
	}
}

void CWorldRenderer::rasterize(const TQuad& q, const TFrameGeom& g) const
{
	const V3 Oc = rot(g.Rt, sub(q.O, g.t));
	const V3 Uc = rot(g.Rt, q.U), Vc = rot(g.Rt, q.V);
	const V3 UxV = cross(Uc, Vc);
	// Landmarks are seen from the front only (U x V points into the wall).
	if (q.frontOnly && !(dot(Oc, UxV) > 0))
		return;

	std::array<V3, 4> P = {Oc, add(Oc, Uc), add(add(Oc, Uc), Vc), add(Oc, Vc)};
	// Frustum culling: all corners outside one plane through the centre.
	{
		const double W = g.W, H = g.H;
		int outL = 0, outR = 0, outT = 0, outB = 0, outN = 0;
		for (const auto& p : P)
		{
			outL += g.fx * p[0] + (g.cx + 0.5) * p[2] < 0;
			outR += (W - 0.5 - g.cx) * p[2] - g.fx * p[0] < 0;
			outT += g.fy * p[1] + (g.cy + 0.5) * p[2] < 0;
			outB += (H - 0.5 - g.cy) * p[2] - g.fy * p[1] < 0;
			outN += p[2] < kNearPlane;
		}
		if (outL == 4 || outR == 4 || outT == 4 || outB == 4 || outN == 4)
			return;
	}
	// Sutherland-Hodgman against Z >= near (one plane: at most 5 vertices).
	std::array<V3, 8> poly;
	int n = 0;
	for (int k = 0; k < 4; k++)
	{
		const V3& a = P[k];
		const V3& b = P[(k + 1) % 4];
		const bool ina = a[2] >= kNearPlane, inb = b[2] >= kNearPlane;
		if (ina)
			poly[n++] = a;
		if (ina != inb)
		{
			const double f = (kNearPlane - a[2]) / (b[2] - a[2]);
			poly[n++] = add(a, scale(sub(b, a), f));
		}
	}
	if (n < 3)
		return;
	std::array<double, 8> px, py;
	double ymin = 1e300, ymax = -1e300;
	for (int k = 0; k < n; k++)
	{
		px[k] = g.fx * poly[k][0] / poly[k][2] + g.cx;
		py[k] = g.fy * poly[k][1] / poly[k][2] + g.cy;
		ymin = std::min(ymin, py[k]), ymax = std::max(ymax, py[k]);
	}
	const int j0 = static_cast<int>(std::max(0.0, std::ceil(ymin)));
	const int j1 = static_cast<int>(std::min(g.H - 1.0, std::ceil(ymax) - 1));
	if (j0 > j1)
		return;

	// Inverse homography pixel -> (s/Z, t/Z, 1/Z): rows of [U V O]^-1 are
	// (V x O, O x U, U x V) / det, times K^-1.
	const double det = dot(Uc, cross(Vc, Oc));
	if (!(std::abs(det) >
	      1e-12 * std::sqrt(dot(Uc, Uc) * dot(Vc, Vc) * dot(Oc, Oc))))
		return;  // seen edge-on
	const std::array<V3, 3> Mi = {
	    scale(cross(Vc, Oc), 1 / det), scale(cross(Oc, Uc), 1 / det),
	    scale(UxV, 1 / det)};
	double h[9];
	for (int r = 0; r < 3; r++)
	{
		h[3 * r + 0] = Mi[r][0] / g.fx;
		h[3 * r + 1] = Mi[r][1] / g.fy;
		h[3 * r + 2] =
		    Mi[r][2] - Mi[r][0] * g.cx / g.fx - Mi[r][1] * g.cy / g.fy;
	}
	const TTexture& tex = m_textures[q.tex];
	const TSpanParams sp{
	    h,
	    q.su,
	    q.sv,
	    q.x0,
	    q.y0,
	    q.l0,
	    q.ls,
	    q.lt,
	    q.id,
	    tex.levels.data(),
	    static_cast<int>(tex.levels.size()) - 1};
	const bool light = m_useLight;
	for (int j = j0; j <= j1; j++)
	{
		// Span of the convex polygon at this row; edges are taken top to
		// bottom so that neighbouring quads share exact edge positions.
		double xl = 1e300, xr = -1e300;
		for (int k = 0; k < n; k++)
		{
			const int k2 = (k + 1) % n;
			double xa = px[k], ya = py[k], xb = px[k2], yb = py[k2];
			if (ya == yb)
				continue;
			if (ya > yb)
				std::swap(xa, xb), std::swap(ya, yb);
			if (!(j >= ya && j < yb))
				continue;
			const double x = xa + (j - ya) * (xb - xa) / (yb - ya);
			xl = std::min(xl, x), xr = std::max(xr, x);
		}
		if (!(xl < xr))
			continue;
		const int i0 = static_cast<int>(std::max(0.0, std::ceil(xl)));
		const int i1 = static_cast<int>(std::min(g.W - 1.0, std::ceil(xr) - 1));
		if (i0 > i1)
			continue;
		float* depth = m_depth[j];
		cv::Vec3b* albedo = m_albedo[j];
		uint16_t* ids = m_ids[j];
		float* lrow = light ? m_light[j] : nullptr;
		if (q.tiled)
		{
			if (light)
				fillRow<true, true, TLevel>(
				    sp, j, i0, i1, depth, albedo, ids, lrow);
			else
				fillRow<true, false, TLevel>(
				    sp, j, i0, i1, depth, albedo, ids, lrow);
		}
		else
		{
			if (light)
				fillRow<false, true, TLevel>(
				    sp, j, i0, i1, depth, albedo, ids, lrow);
			else
				fillRow<false, false, TLevel>(
				    sp, j, i0, i1, depth, albedo, ids, lrow);
		}
	}
}

TRenderedFrame CWorldRenderer::render(
    const mrpt::poses::CPose3D& pose, const mrpt::img::TCamera& cam,
    const TFrameEffects& fx, std::mt19937& rng) const
{
	updateCameraCache(cam);
	const TCameraCache& cc = m_cam;
	const int W = cc.canvasW, H = cc.canvasH;
	m_depth.create(H, W);
	m_albedo.create(H, W);
	m_ids.create(H, W);
	m_depth.setTo(0);
	m_ids.setTo(0);
	m_useLight = m_lighting.gradient != 0;
	if (m_useLight)
		m_light.create(H, W);

	TFrameGeom g;
	const auto& R = pose.getRotationMatrix();
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			g.Rt[3 * r + c] = R(c, r);
	g.t = {pose.x(), pose.y(), pose.z()};
	g.fx = cc.K[0], g.fy = cc.K[1];
	g.cx = cc.K[2] + cc.ox, g.cy = cc.K[3] + cc.oy;
	g.W = W, g.H = H;

	// Front to back (fewer texture fetches), floor and ceiling last: walls
	// stand on the floor, so it never hides them.
	m_order.clear();
	for (size_t k = 0; k < m_quads.size(); k++)
	{
		const TQuad& q = m_quads[k];
		const V3 d = sub(g.t, q.O);
		const double s = std::clamp(dot(d, q.U) / dot(q.U, q.U), 0.0, 1.0);
		const double t = std::clamp(dot(d, q.V) / dot(q.V, q.V), 0.0, 1.0);
		const V3 e = sub(add(q.O, add(scale(q.U, s), scale(q.V, t))), g.t);
		m_order.emplace_back((q.background ? 1e30 : 0) + dot(e, e), k);
	}
	std::sort(m_order.begin(), m_order.end());
	for (const auto& o : m_order)
		rasterize(m_quads[o.second], g);

	// Shading: pixel = gain * albedo * light + offset.
	const double G = fx.gain * m_lighting.gain;
	const double off = fx.offset + m_lighting.offset;
	cv::Mat out(
	    static_cast<int>(cam.nrows), static_cast<int>(cam.ncols), CV_8UC3);
	cv::Mat* shadedPtr = &out;
	if (cc.distorted)
	{
		m_ideal.create(H, W);
		shadedPtr = &m_ideal;
	}
	cv::Mat& shaded = *shadedPtr;
	std::array<uint8_t, 256> lut;
	for (int k = 0; k < 256; k++)
		lut[k] = cv::saturate_cast<uint8_t>(G * k + off);
	for (int j = 0; j < H; j++)
	{
		const float* d = m_depth[j];
		const uint8_t* a = m_albedo.ptr<uint8_t>(j);
		const float* l = m_useLight ? m_light[j] : nullptr;
		uint8_t* o = shaded.ptr<uint8_t>(j);
		for (int i = 0; i < W; i++, a += 3, o += 3)
		{
			if (!(d[i] > 0))
				o[0] = o[1] = o[2] = 0;
			else if (!l)
				o[0] = lut[a[0]], o[1] = lut[a[1]], o[2] = lut[a[2]];
			else
				for (int k = 0; k < 3; k++)
					o[k] = cv::saturate_cast<uint8_t>(G * a[k] * l[i] + off);
		}
	}
	if (cc.distorted)
		cv::remap(
		    m_ideal, out, cc.map1, cc.map2, cv::INTER_LINEAR,
		    cv::BORDER_CONSTANT, cv::Scalar::all(0));
	if (fx.noise_std > 0)
	{
		const uint64_t seed = (static_cast<uint64_t>(rng()) << 32) | rng();
		addNoise(out, fx.noise_std, seed);
	}
	if (fx.motion_blur_px > 1)
	{
		const int k = static_cast<int>(std::lround(fx.motion_blur_px));
		if (k > 1)
			cv::blur(out, out, cv::Size(k, 1));
	}

	TRenderedFrame frame;
	frame.image = mrpt::img::CImage(out, mrpt::img::SHALLOW_COPY);

	// Visible fractions from the id buffer.
	m_counts.assign(m_landmarks.size(), 0.0);
	if (!m_landmarks.empty())
		for (int j = 0; j < H; j++)
		{
			const uint16_t* ids = m_ids[j];
			const uint8_t* in = cc.distorted ? cc.inside[j] : nullptr;
			for (int i = 0; i < W; i++)
				if (ids[i] && (!in || in[i]))
					m_counts[ids[i] - 1] += 1;
		}
	for (size_t k = 0; k < m_landmarks.size(); k++)
	{
		if (m_counts[k] <= 0)
			continue;
		const auto& lm = m_landmarks[k];
		TVisibleLandmark v;
		v.index = k;
		v.id = lm.id;
		std::array<double, 4> ux, uy;  // ideal pixels, for the area
		bool front = true;
		for (int c = 0; c < 4 && front; c++)
		{
			const V3 p = rot(
			    g.Rt,
			    sub({lm.corners[c].x, lm.corners[c].y, lm.corners[c].z}, g.t));
			if (!(p[2] > kNearPlane))
			{
				front = false;
				break;
			}
			const double x = p[0] / p[2], y = p[1] / p[2];
			ux[c] = cc.K[0] * x + cc.K[2], uy[c] = cc.K[1] * y + cc.K[3];
			double xd = x, yd = y;
			if (cc.distorted)
				distortNormalised(cc.dist, x, y, xd, yd);
			v.corners[c].x = static_cast<float>(cc.K[0] * xd + cc.K[2]);
			v.corners[c].y = static_cast<float>(cc.K[1] * yd + cc.K[3]);
		}
		if (!front)
			continue;
		double area = 0;
		for (int c = 0; c < 4; c++)
			area += ux[c] * uy[(c + 1) % 4] - ux[(c + 1) % 4] * uy[c];
		area = std::abs(area) / 2;
		if (!(area > 0))
			continue;
		v.visible_fraction = std::min(1.0, m_counts[k] / area);
		frame.landmarks.push_back(std::move(v));
	}
	return frame;
}

}  // namespace gvgmap::sim
