#include <gvgmap/sim/textures.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace gvgmap::sim
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

/** splitmix64: our own generator, so that textures are the same with every
 * standard library (std distributions are implementation-defined). */
class TRand
{
public:
	explicit TRand(uint64_t seed) : m_s(seed) {}
	uint64_t next()
	{
		uint64_t z = (m_s += 0x9E3779B97F4A7C15ull);
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
		return z ^ (z >> 31);
	}
	/** [0, 1) */
	double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }
	double uniform(double a, double b) { return a + (b - a) * uniform(); }
	/** [0, n) */
	int below(int n) { return static_cast<int>(uniform() * n); }

private:
	uint64_t m_s;
};

uint64_t seedOf(const std::string& name, uint32_t seed)
{
	uint64_t h = 1469598103934665603ull;  // FNV-1a
	for (const char c : name)
	{
		h ^= static_cast<uint8_t>(c);
		h *= 1099511628211ull;
	}
	return h ^ (static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ull);
}

/** Tileable value noise in [0, 1]: random values on a cellsX x cellsY grid
 * (wrapping), smoothstep-interpolated. cells must divide nothing in
 * particular: the grid wraps over the whole texture. */
cv::Mat1f valueNoise(int size, int cellsX, int cellsY, TRand& rng)
{
	std::vector<float> g(static_cast<size_t>(cellsX) * cellsY);
	for (auto& v : g)
		v = static_cast<float>(rng.uniform());
	// Column indices and weights once, rows then only interpolate.
	std::vector<int> ix0(size), ix1(size);
	std::vector<float> wx(size);
	for (int x = 0; x < size; x++)
	{
		const double fx = static_cast<double>(x) * cellsX / size;
		ix0[x] = static_cast<int>(fx) % cellsX;
		ix1[x] = (ix0[x] + 1) % cellsX;
		const double tx = fx - std::floor(fx);
		wx[x] = static_cast<float>(tx * tx * (3 - 2 * tx));
	}
	cv::Mat1f out(size, size);
	for (int y = 0; y < size; y++)
	{
		const double fy = static_cast<double>(y) * cellsY / size;
		const int iy0 = static_cast<int>(fy) % cellsY;
		const int iy1 = (iy0 + 1) % cellsY;
		double ty = fy - std::floor(fy);
		const float wy = static_cast<float>(ty * ty * (3 - 2 * ty));
		const float* g0 = &g[static_cast<size_t>(iy0) * cellsX];
		const float* g1 = &g[static_cast<size_t>(iy1) * cellsX];
		float* row = out[y];
		for (int x = 0; x < size; x++)
		{
			const float top = g0[ix0[x]] + (g0[ix1[x]] - g0[ix0[x]]) * wx[x];
			const float bot = g1[ix0[x]] + (g1[ix1[x]] - g1[ix0[x]]) * wx[x];
			row[x] = top + (bot - top) * wy;
		}
	}
	return out;
}

/** Fractal sum of value noise, zero mean, roughly in [-1, 1]. */
cv::Mat1f fractalNoise(
    int size, int baseCells, int octaves, TRand& rng, double persistence = 0.5)
{
	cv::Mat1f acc(size, size, 0.f);
	double amp = 1, total = 0;
	int cells = baseCells;
	for (int o = 0; o < octaves && cells <= size; o++, cells *= 2)
	{
		acc += valueNoise(size, cells, cells, rng) * amp;
		total += amp;
		amp *= persistence;
	}
	acc = acc / total;
	acc -= 0.5;
	return acc * 2.0;
}

cv::Vec3b toPixel(double b, double g, double r)
{
	return {
	    cv::saturate_cast<uint8_t>(b), cv::saturate_cast<uint8_t>(g),
	    cv::saturate_cast<uint8_t>(r)};
}

/** base colour (BGR) modulated by (1 + amp * noise) per pixel. */
cv::Mat3b modulate(const cv::Scalar& base, const cv::Mat1f& noise, double amp)
{
	cv::Mat3b out(noise.size());
	for (int y = 0; y < noise.rows; y++)
		for (int x = 0; x < noise.cols; x++)
		{
			const double m = 1 + amp * noise(y, x);
			out(y, x) = toPixel(base[0] * m, base[1] * m, base[2] * m);
		}
	return out;
}

/** Adds white grey-level noise of +-amp. */
void addGrain(cv::Mat3b& img, double amp, TRand& rng)
{
	for (int y = 0; y < img.rows; y++)
		for (int x = 0; x < img.cols; x++)
		{
			const double n = rng.uniform(-amp, amp);
			cv::Vec3b& p = img(y, x);
			p = toPixel(p[0] + n, p[1] + n, p[2] + n);
		}
}

/** A saturated colour of random hue (BGR). */
cv::Scalar vividColour(TRand& rng, double sat = 0.9, double val = 0.95)
{
	const double h = rng.uniform() * 6;
	const int i = static_cast<int>(h) % 6;
	const double f = h - std::floor(h);
	const double v = 255 * val, p = v * (1 - sat), q = v * (1 - sat * f),
	             t = v * (1 - sat * (1 - f));
	double r = v, g = t, b = p;
	switch (i)
	{
		case 1:
			r = q, g = v, b = p;
			break;
		case 2:
			r = p, g = v, b = t;
			break;
		case 3:
			r = p, g = q, b = v;
			break;
		case 4:
			r = t, g = p, b = v;
			break;
		case 5:
			r = v, g = p, b = q;
			break;
		default:
			break;
	}
	return {b, g, r};
}

int px(double frac, int size)
{
	return static_cast<int>(std::lround(frac * size));
}

cv::Mat3b texPlain(int S, TRand& rng)
{
	cv::Mat3b img = modulate({236, 236, 236}, fractalNoise(S, 4, 4, rng), 0.02);
	addGrain(img, 2.5, rng);
	return img;
}

cv::Mat3b texTiles(int S, TRand& rng)
{
	// 2 x 2 tiles per texture, grout lines on the wrap-around edges.
	const int n = 2, cell = S / n, grout = std::max(2, S / 64);
	const cv::Mat1f mottle = fractalNoise(S, 8, 4, rng);
	std::array<double, n * n> shade{};
	for (auto& s : shade)
		s = rng.uniform(0.88, 1.0);
	cv::Mat3b img(S, S);
	for (int y = 0; y < S; y++)
		for (int x = 0; x < S; x++)
		{
			const int tx = std::min(x / cell, n - 1),
			          ty = std::min(y / cell, n - 1);
			const int lx = x - tx * cell, ly = y - ty * cell;
			const bool isGrout = lx < grout / 2 ||
			                     lx >= cell - (grout + 1) / 2 ||
			                     ly < grout / 2 || ly >= cell - (grout + 1) / 2;
			const double v =
			    isGrout ? 150
			            : 240 * shade[ty * n + tx] * (1 + 0.04 * mottle(y, x));
			img(y, x) = toPixel(v, v, v);
		}
	addGrain(img, 3, rng);
	return img;
}

cv::Mat3b texConcrete(int S, TRand& rng)
{
	cv::Mat3b img =
	    modulate({195, 197, 200}, fractalNoise(S, 4, 6, rng, 0.6), 0.14);
	const int dots = S * S / 300;
	for (int i = 0; i < dots; i++)
	{
		const int x = rng.below(S), y = rng.below(S);
		const double d = rng.uniform(0.55, 0.85);
		cv::Vec3b& p = img(y, x);
		p = toPixel(p[0] * d, p[1] * d, p[2] * d);
	}
	addGrain(img, 6, rng);
	return img;
}

cv::Mat3b texBrick(int S, TRand& rng)
{
	// 16 courses of 4 bricks, running bond; everything divides S = 2^k.
	const int rows = 16, perRow = 4;
	const int bh = S / rows, bw = S / perRow, mortar = std::max(1, S / 128);
	std::vector<double> shade(rows * perRow);
	for (auto& s : shade)
		s = rng.uniform(0.8, 1.08);
	const cv::Mat1f noise = fractalNoise(S, 16, 4, rng);
	cv::Mat3b img(S, S);
	for (int y = 0; y < S; y++)
	{
		const int r = std::min(y / bh, rows - 1);
		const int shift = (r % 2) * bw / 2;
		for (int x = 0; x < S; x++)
		{
			const int xs = (x + shift) % S;
			const int c = std::min(xs / bw, perRow - 1);
			const int lx = xs - c * bw, ly = y - r * bh;
			const double n = noise(y, x);
			if (lx < mortar || ly < mortar)
				img(y, x) = toPixel(
				    205 * (1 + 0.05 * n), 210 * (1 + 0.05 * n),
				    215 * (1 + 0.05 * n));
			else
			{
				const double s = shade[r * perRow + c] * (1 + 0.12 * n);
				img(y, x) = toPixel(95 * s, 120 * s, 205 * s);
			}
		}
	}
	addGrain(img, 5, rng);
	return img;
}

/** Wood grain running along x (transposed for vertical grain). */
cv::Mat3b woodGrain(
    int S, TRand& rng, const cv::Scalar& light, const cv::Scalar& dark,
    int planks)
{
	const cv::Mat1f warp = fractalNoise(S, 2, 3, rng);
	cv::Mat1f streaks = valueNoise(S, 4, S / 2, rng);
	std::vector<double> plankShade(planks);
	for (auto& p : plankShade)
		p = rng.uniform(0.9, 1.05);
	const int rings = 6 + rng.below(4);
	const int ph = S / planks;
	cv::Mat3b img(S, S);
	for (int y = 0; y < S; y++)
	{
		const int pk = std::min(y / ph, planks - 1);
		for (int x = 0; x < S; x++)
		{
			const double g =
			    0.5 + 0.5 * std::sin(
			                    2 * kPi *
			                    (rings * static_cast<double>(y) / S +
			                     0.35 * warp(y, x)));
			const double m = std::pow(g, 3) * 0.7 + 0.3 * streaks(y, x);
			double s = plankShade[pk];
			if (y - pk * ph < std::max(1, S / 128))
				s *= 0.6;  // seam
			img(y, x) = toPixel(
			    s * (light[0] + (dark[0] - light[0]) * m),
			    s * (light[1] + (dark[1] - light[1]) * m),
			    s * (light[2] + (dark[2] - light[2]) * m));
		}
	}
	addGrain(img, 3, rng);
	return img;
}

cv::Mat3b texWood(int S, TRand& rng)
{
	return woodGrain(S, rng, {130, 180, 225}, {60, 105, 160}, 4);
}

cv::Mat3b texCarpet(int S, TRand& rng)
{
	const cv::Mat1f fibres = valueNoise(S, S / 2, S / 2, rng);
	const cv::Mat1f blotch = fractalNoise(S, 4, 3, rng);
	const int period = S / 8;
	cv::Mat3b img(S, S);
	for (int y = 0; y < S; y++)
		for (int x = 0; x < S; x++)
		{
			// faint diamond weave
			const int d1 = (x + y) % period, d2 = (x - y + S) % period;
			const double weave = (d1 < 2 || d2 < 2) ? 0.9 : 1.0;
			const double v =
			    175 * weave *
			    (1 + 0.35 * (fibres(y, x) - 0.5) + 0.06 * blotch(y, x));
			img(y, x) = toPixel(v * 1.02, v, v * 0.98);
		}
	addGrain(img, 8, rng);
	return img;
}

cv::Mat3b texPoster(int S, uint32_t seed, TRand& rng)
{
	cv::Mat3b img(S, S);
	img.setTo(vividColour(rng, rng.uniform(0.3, 1.0), rng.uniform(0.6, 1.0)));
	// Bands: horizontal, vertical or diagonal.
	const int orient = rng.below(3), nb = 2 + rng.below(4);
	for (int i = 0; i < nb; i++)
	{
		const double c = rng.uniform(), w = rng.uniform(0.04, 0.15);
		const cv::Scalar col = vividColour(rng);
		std::array<cv::Point, 4> p;
		if (orient == 0)
			p = {
			    cv::Point(0, px(c - w, S)), cv::Point(S, px(c - w, S)),
			    cv::Point(S, px(c + w, S)), cv::Point(0, px(c + w, S))};
		else if (orient == 1)
			p = {
			    cv::Point(px(c - w, S), 0), cv::Point(px(c + w, S), 0),
			    cv::Point(px(c + w, S), S), cv::Point(px(c - w, S), S)};
		else
			p = {
			    cv::Point(px(2 * c - 1 - w, S), S),
			    cv::Point(px(2 * c - w, S), 0), cv::Point(px(2 * c + w, S), 0),
			    cv::Point(px(2 * c - 1 + w, S), S)};
		cv::fillConvexPoly(img, p.data(), 4, col, cv::LINE_AA);
	}
	// Shapes.
	const int ns = 3 + rng.below(5);
	for (int i = 0; i < ns; i++)
	{
		const cv::Scalar col = vividColour(rng, 1.0, rng.uniform(0.2, 1.0));
		const cv::Point c(
		    px(rng.uniform(0.1, 0.9), S), px(rng.uniform(0.1, 0.75), S));
		const int r = px(rng.uniform(0.06, 0.2), S);
		switch (rng.below(3))
		{
			case 0:
				cv::circle(img, c, r, col, cv::FILLED, cv::LINE_AA);
				break;
			case 1:
				cv::rectangle(
				    img, c - cv::Point(r, r * 2 / 3),
				    c + cv::Point(r, r * 2 / 3), col, cv::FILLED, cv::LINE_AA);
				break;
			default:
			{
				const double a0 = rng.uniform(0, 2 * kPi);
				std::array<cv::Point, 3> t;
				for (int k = 0; k < 3; k++)
					t[k] = c + cv::Point(
					               static_cast<int>(
					                   r * std::cos(a0 + k * 2 * kPi / 3)),
					               static_cast<int>(
					                   r * std::sin(a0 + k * 2 * kPi / 3)));
				cv::fillConvexPoly(img, t.data(), 3, col, cv::LINE_AA);
			}
		}
	}
	// Title line in a box, at a seed-dependent height.
	const std::string text = "POSTER " + std::to_string(seed);
	const double fs = 0.55 * S / 256.0;
	const int th = std::max(1, S / 128);
	int base = 0;
	const cv::Size ts =
	    cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, fs, th, &base);
	const int ty = px(rng.uniform(0.78, 0.92), S);
	const int tx = std::max(2, (S - ts.width) / 2);
	cv::rectangle(
	    img, cv::Point(tx - 4, ty - ts.height - 4),
	    cv::Point(tx + ts.width + 4, ty + base + 2), cv::Scalar(250, 250, 250),
	    cv::FILLED);
	cv::putText(
	    img, text, cv::Point(tx, ty), cv::FONT_HERSHEY_DUPLEX, fs,
	    cv::Scalar(20, 20, 20), th, cv::LINE_AA);
	// Thin white margin, as printed posters have.
	cv::rectangle(
	    img, cv::Point(0, 0), cv::Point(S - 1, S - 1),
	    cv::Scalar(245, 245, 245), std::max(1, S / 64));
	return img;
}

/** A bevelled rectangle: dark edge top/left, light edge bottom/right. */
void bevel(cv::Mat3b& img, const cv::Rect& r, int w, double dark, double light)
{
	cv::Mat3b roi = img(r & cv::Rect(0, 0, img.cols, img.rows));
	for (int y = 0; y < roi.rows; y++)
		for (int x = 0; x < roi.cols; x++)
		{
			double m = 1;
			if (x < w || y < w)
				m = dark;
			else if (x >= roi.cols - w || y >= roi.rows - w)
				m = light;
			if (m != 1)
			{
				cv::Vec3b& p = roi(y, x);
				p = toPixel(p[0] * m, p[1] * m, p[2] * m);
			}
		}
}

cv::Mat3b texDoor(int S, TRand& rng)
{
	const double tone = rng.uniform(0.85, 1.1);
	cv::Mat3b grain = woodGrain(
	    S, rng, cv::Scalar(120, 165, 210) * tone,
	    cv::Scalar(55, 95, 150) * tone, 1);
	cv::Mat3b img;
	cv::transpose(grain, img);  // vertical grain
	// Frame (the door casing).
	const int f = std::max(2, S / 20);
	cv::rectangle(img, cv::Rect(0, 0, S, S), cv::Scalar(70, 80, 90), f * 2);
	// Recessed panels: 2 or 4.
	const int cols = 1 + rng.below(2);
	const int pw = (S - 2 * f - (cols + 1) * S / 12) / cols;
	for (int c = 0; c < cols; c++)
		for (int r = 0; r < 2; r++)
		{
			const int x0 = f + S / 12 + c * (pw + S / 12);
			const int y0 = r == 0 ? S / 10 : S / 2 + S / 16;
			const int h = r == 0 ? S / 2 - S / 10 - S / 32 : S - S / 10 - y0;
			bevel(img, cv::Rect(x0, y0, pw, h), std::max(1, S / 80), 0.6, 1.25);
		}
	// Handle on the right, at mid height.
	const cv::Point h(px(0.84, S), px(0.52, S));
	cv::circle(
	    img, h, std::max(2, S / 36), cv::Scalar(150, 150, 155), cv::FILLED,
	    cv::LINE_AA);
	cv::rectangle(
	    img, h + cv::Point(-S / 11, -S / 90), h + cv::Point(0, S / 90),
	    cv::Scalar(200, 200, 205), cv::FILLED, cv::LINE_AA);
	cv::circle(
	    img, h + cv::Point(0, S / 14), std::max(1, S / 90),
	    cv::Scalar(30, 30, 30), cv::FILLED, cv::LINE_AA);
	return img;
}

cv::Mat3b texCupboard(int S, TRand& rng)
{
	const cv::Scalar base =
	    vividColour(rng, rng.uniform(0.05, 0.35), rng.uniform(0.75, 0.95));
	cv::Mat3b img = modulate(base, fractalNoise(S, 8, 3, rng), 0.03);
	addGrain(img, 2, rng);
	const int f = std::max(2, S / 32);
	const cv::Scalar edge = base * 0.55;
	cv::rectangle(img, cv::Rect(0, 0, S, S), edge, f * 2);
	// Kick plate.
	cv::rectangle(
	    img, cv::Rect(0, S - S / 12, S, S / 12), base * 0.3, cv::FILLED);
	// Optional drawer row on top.
	const bool drawer = rng.below(2) == 1;
	const int top = drawer ? S / 4 : f;
	if (drawer)
	{
		cv::line(
		    img, cv::Point(f, top), cv::Point(S - f, top), edge,
		    std::max(1, S / 100));
		cv::rectangle(
		    img, cv::Point(S / 2 - S / 10, top / 2 - S / 120),
		    cv::Point(S / 2 + S / 10, top / 2 + S / 120),
		    cv::Scalar(60, 60, 60), cv::FILLED);
	}
	// Two doors with bar handles near the middle line.
	cv::line(
	    img, cv::Point(S / 2, top), cv::Point(S / 2, S - S / 12), edge,
	    std::max(1, S / 100));
	const int hy0 = top + (S - S / 12 - top) / 3, hy1 = hy0 + S / 6;
	for (const int hx : {S / 2 - S / 20, S / 2 + S / 20})
		cv::line(
		    img, cv::Point(hx, hy0), cv::Point(hx, hy1), cv::Scalar(50, 50, 55),
		    std::max(2, S / 60), cv::LINE_AA);
	return img;
}

cv::Mat3b texWindow(int S, TRand& rng)
{
	const cv::Mat1f clouds = fractalNoise(S, 4, 4, rng);
	cv::Mat3b img(S, S);
	const double refl = rng.uniform(0.2, 0.8);
	for (int y = 0; y < S; y++)
		for (int x = 0; x < S; x++)
		{
			const double h = static_cast<double>(y) / S;
			// sky: bright blue-white, whiter low down, a reflection streak
			double b = 250, g = 228 + 20 * h, r = 205 + 40 * h;
			const double c =
			    std::max(0.0, static_cast<double>(clouds(y, x))) * 60;
			g += c, r += c;
			const double d =
			    std::abs((static_cast<double>(x) / S + h) * 0.5 - refl);
			if (d < 0.05)
				b += 10, g += 15, r += 15;
			img(y, x) = toPixel(b, g, r);
		}
	const cv::Scalar frame(225, 228, 230);
	const int f = std::max(3, S / 14), m = std::max(2, S / 28);
	cv::rectangle(img, cv::Rect(0, 0, S, S), frame, f * 2);
	const int split = px(rng.uniform(0.3, 0.45), S);
	cv::rectangle(img, cv::Rect(S / 2 - m / 2, 0, m, S), frame, cv::FILLED);
	cv::rectangle(img, cv::Rect(0, split - m / 2, S, m), frame, cv::FILLED);
	// Shadow line inside the frame.
	cv::rectangle(
	    img, cv::Rect(f, f, S - 2 * f, S - 2 * f), cv::Scalar(150, 150, 150),
	    1);
	return img;
}

cv::Mat3b texNoticeBoard(int S, TRand& rng)
{
	cv::Mat3b img =
	    modulate({80, 130, 180}, fractalNoise(S, 16, 4, rng, 0.7), 0.2);
	addGrain(img, 22, rng);  // cork speckle
	const int f = std::max(2, S / 40);
	cv::rectangle(img, cv::Rect(0, 0, S, S), cv::Scalar(185, 185, 190), f * 2);
	const int sheets = 4 + rng.below(4);
	const std::array<cv::Scalar, 4> paper = {
	    cv::Scalar(245, 245, 245), cv::Scalar(170, 240, 250),
	    cv::Scalar(215, 200, 250), cv::Scalar(210, 245, 215)};
	for (int i = 0; i < sheets; i++)
	{
		const cv::Point2d c(
		    rng.uniform(0.2, 0.8) * S, rng.uniform(0.2, 0.8) * S);
		const double w = rng.uniform(0.15, 0.28) * S, h = w * 1.41;
		const double a = rng.uniform(-0.15, 0.15);
		const cv::Point2d ex(std::cos(a), std::sin(a)),
		    ey(-std::sin(a), std::cos(a));
		auto at = [&](double u, double v)
		{
			const cv::Point2d p = c + ex * (u * w) + ey * (v * h);
			return cv::Point(static_cast<int>(p.x), static_cast<int>(p.y));
		};
		const std::array<cv::Point, 4> q = {
		    at(-0.5, -0.5), at(0.5, -0.5), at(0.5, 0.5), at(-0.5, 0.5)};
		cv::fillConvexPoly(
		    img, q.data(), 4, cv::Scalar(40, 60, 80),
		    cv::LINE_AA);  // shadow edge
		const std::array<cv::Point, 4> q2 = {
		    at(-0.48, -0.49), at(0.48, -0.49), at(0.48, 0.48), at(-0.48, 0.48)};
		cv::fillConvexPoly(img, q2.data(), 4, paper[rng.below(4)], cv::LINE_AA);
		// Heading and lines of "text".
		cv::line(
		    img, at(-0.38, -0.36), at(0.1, -0.36), cv::Scalar(30, 30, 30),
		    std::max(1, S / 90), cv::LINE_AA);
		const int lines = 4 + rng.below(5);
		for (int l = 0; l < lines; l++)
		{
			const double v = -0.22 + 0.6 * l / lines;
			cv::line(
			    img, at(-0.38, v), at(rng.uniform(0.0, 0.38), v),
			    cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
		}
		cv::circle(
		    img, at(0, -0.44), std::max(2, S / 70), vividColour(rng),
		    cv::FILLED, cv::LINE_AA);
	}
	return img;
}

}  // namespace

const std::vector<std::string>& textureNames()
{
	static const std::vector<std::string> names = {
	    "plain",  "tiles", "concrete", "brick",  "wood",        "carpet",
	    "poster", "door",  "cupboard", "window", "notice_board"};
	return names;
}

cv::Mat makeTexture(const std::string& name, uint32_t seed, int size)
{
	if (size < 16)
		throw std::invalid_argument(
		    "makeTexture: size " + std::to_string(size) + " < 16");
	TRand rng(seedOf(name, seed));
	const int S = size;
	if (name == "plain")
		return texPlain(S, rng);
	if (name == "tiles")
		return texTiles(S, rng);
	if (name == "concrete")
		return texConcrete(S, rng);
	if (name == "brick")
		return texBrick(S, rng);
	if (name == "wood")
		return texWood(S, rng);
	if (name == "carpet")
		return texCarpet(S, rng);
	if (name == "poster")
		return texPoster(S, seed, rng);
	if (name == "door")
		return texDoor(S, rng);
	if (name == "cupboard")
		return texCupboard(S, rng);
	if (name == "window")
		return texWindow(S, rng);
	if (name == "notice_board")
		return texNoticeBoard(S, rng);
	throw std::invalid_argument(
	    "unknown texture '" + name +
	    "' (plain, tiles, concrete, brick, wood, carpet, poster, door, "
	    "cupboard, window, notice_board)");
}

const cv::Mat& CTextureLibrary::get(const std::string& name, uint32_t seed)
{
	const auto key = std::make_pair(name, seed);
	auto it = m_cache.find(key);
	if (it == m_cache.end())
		it = m_cache.emplace(key, makeTexture(name, seed, m_size)).first;
	return it->second;
}

}  // namespace gvgmap::sim
