#include <gtest/gtest.h>
#include <gvgmap/sim/CWorldRenderer.h>
#include <mrpt/core/bits_math.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

using gvgmap::sim::CWorldRenderer;
using gvgmap::sim::TFrameEffects;
using gvgmap::sim::TLandmark;
using gvgmap::sim::TRenderedFrame;
using gvgmap::sim::TVisibleLandmark;
using gvgmap::sim::TWallSegment;
using gvgmap::sim::TWorld;
using mrpt::DEG2RAD;
using mrpt::poses::CPose3D;

namespace
{
constexpr double kF = 500;

mrpt::img::TCamera camera(int w = 640, int h = 480)
{
	mrpt::img::TCamera c;
	c.ncols = w, c.nrows = h;
	c.setIntrinsicParamsFromValues(kF, kF, (w - 1) / 2.0, (h - 1) / 2.0);
	return c;
}

/** Optical frame looking along world +x (yaw turns it left), no tilt. */
CPose3D lookingAlongX(double x, double y, double z, double yawDeg = 0)
{
	return CPose3D(x, y, z, DEG2RAD(yawDeg - 90), 0, DEG2RAD(-90.0));
}

TFrameEffects noNoise()
{
	TFrameEffects fx;
	fx.noise_std = 0;
	return fx;
}

TWallSegment wall(
    double x0, double y0, double x1, double y1,
    mrpt::img::TColor c = {200, 200, 200})
{
	TWallSegment w;
	w.a = {x0, y0}, w.b = {x1, y1};
	w.look.texture = "plain";
	w.look.color = c;
	return w;
}

/** A red landmark on the plane x = X, seen from x < X; y from yl (left) to
 * yr (right, yr < yl). */
TLandmark redPoster(
    const std::string& id, double X, double yl, double yr, double z0, double h)
{
	TLandmark l;
	l.id = id;
	l.base_left = {X, yl}, l.base_right = {X, yr};
	l.elevation = z0, l.height = h;
	l.look.texture = "plain";
	l.look.color = {255, 0, 0};
	return l;
}

/** One wall across x = X (from y = -halfWidth to +halfWidth). */
TWorld wallWorld(double X, double halfWidth = 6)
{
	TWorld w;
	w.walls.push_back(wall(X, halfWidth, X, -halfWidth));
	w.floor.texture = "plain";
	w.floor.color = {90, 90, 90};
	w.ceiling.color = {90, 90, 90};
	w.updateBounds();
	return w;
}

const cv::Mat& bgr(const TRenderedFrame& f)
{
	return f.image.asCvMatRef();
}

/** Red landmark (BGR 0, 0, 236) over the grey wall (185): a pixel at least
 * half red, so that blended edge pixels split evenly. */
bool isRed(const cv::Vec3b& p)
{
	return p[2] > 150 && p[1] < 92 && p[0] < 92;
}

std::vector<cv::Point> redPixels(const cv::Mat& img)
{
	std::vector<cv::Point> pts;
	for (int v = 0; v < img.rows; v++)
		for (int u = 0; u < img.cols; u++)
			if (isRed(img.at<cv::Vec3b>(v, u)))
				pts.emplace_back(u, v);
	return pts;
}

/** Pixel of `pts` extreme along direction (du, dv). */
cv::Point extreme(const std::vector<cv::Point>& pts, int du, int dv)
{
	return *std::max_element(
	    pts.begin(), pts.end(),
	    [&](const cv::Point& a, const cv::Point& b)
	    { return a.x * du + a.y * dv < b.x * du + b.y * dv; });
}

const TVisibleLandmark* findLandmark(
    const TRenderedFrame& f, const std::string& id)
{
	for (const auto& l : f.landmarks)
		if (l.id == id)
			return &l;
	return nullptr;
}

/** Corners of a landmark in the image, in TLandmark order (bottom-left,
 * bottom-right, top-right, top-left): the region's extreme pixels towards
 * each, moved half a pixel outwards, where the edge lies between the last
 * pixel centre inside and the first outside. */
std::array<cv::Point2d, 4> imageCorners(const std::vector<cv::Point>& red)
{
	const int dir[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
	std::array<cv::Point2d, 4> c;
	for (int k = 0; k < 4; k++)
		c[k] = cv::Point2d(extreme(red, dir[k][0], dir[k][1])) +
		       cv::Point2d(0.5 * dir[k][0], 0.5 * dir[k][1]);
	return c;
}

double meanGrey(const cv::Mat& img)
{
	const cv::Scalar m = cv::mean(img);
	return (m[0] + m[1] + m[2]) / 3;
}

}  // namespace

TEST(CWorldRenderer, poseConventionOfTheOpticalFrame)
{
	// Pose (x, y, 1.2, -90, 0, -90 deg): optical axis = world +x, image
	// right = world -y, image down = world -z.
	const CPose3D pose = lookingAlongX(0, 0, 1.2);
	const auto cam = camera();
	mrpt::img::TPixelCoordf p;
	ASSERT_TRUE(CWorldRenderer::projectPoint(pose, cam, {5, 0, 1.2}, p));
	EXPECT_NEAR(p.x, cam.cx(), 1e-4);
	EXPECT_NEAR(p.y, cam.cy(), 1e-4);
	ASSERT_TRUE(CWorldRenderer::projectPoint(pose, cam, {5, -1, 0.2}, p));
	EXPECT_NEAR(p.x, cam.cx() + kF * 1 / 5, 1e-3);  // right
	EXPECT_NEAR(p.y, cam.cy() + kF * 1 / 5, 1e-3);  // down
	EXPECT_FALSE(CWorldRenderer::projectPoint(pose, cam, {-5, 0, 1.2}, p));

	// The rendered image agrees: a poster straight ahead sits at the centre.
	TWorld w = wallWorld(4);
	w.landmarks.push_back(redPoster("p", 4, 0.3, -0.3, 0.9, 0.6));
	const CWorldRenderer r(w);
	std::mt19937 rng(1);
	const auto f = r.render(pose, cam, noNoise(), rng);
	const auto red = redPixels(bgr(f));
	ASSERT_FALSE(red.empty());
	cv::Point2d c(0, 0);
	for (const auto& q : red)
		c += cv::Point2d(q);
	c *= 1.0 / red.size();
	EXPECT_NEAR(c.x, cam.cx(), 0.5);
	EXPECT_NEAR(c.y, cam.cy(), 0.5);
	ASSERT_EQ(f.landmarks.size(), 1u);
	// corners in TLandmark order: bottom-left first, top-left last
	const auto& k = f.landmarks[0].corners;
	EXPECT_LT(k[0].x, k[1].x);
	EXPECT_GT(k[0].y, k[3].y);
}

TEST(CWorldRenderer, imageSizeAndBlackOutsideTheWorld)
{
	const CWorldRenderer r(wallWorld(4, 1));
	std::mt19937 rng(1);
	const auto cam = camera(320, 200);
	// Looking away from the only wall, past the floor and ceiling (+1 m).
	const auto f =
	    r.render(lookingAlongX(-5, 0, 1.2, 180), cam, noNoise(), rng);
	EXPECT_EQ(f.image.getWidth(), 320u);
	EXPECT_EQ(f.image.getHeight(), 200u);
	EXPECT_EQ(f.image.channelCount(), 3u);
	EXPECT_EQ(f.image.getChannelsOrder(), "BGR");
	EXPECT_EQ(cv::countNonZero(bgr(f).reshape(1)), 0);
}

TEST(CWorldRenderer, posterCornersLandWhereProjected)
{
	TWorld w = wallWorld(4);
	w.landmarks.push_back(redPoster("p", 4, 0.9, 0.1, 1.0, 0.7));
	const CWorldRenderer r(w);
	const auto cam = camera();
	std::mt19937 rng(1);
	// Fronto-parallel, then an oblique view (yaw 25 deg) and a tilted one.
	for (const CPose3D& pose :
	     {lookingAlongX(0, 0, 1.2), lookingAlongX(0.5, -1.0, 1.1, 25),
	      CPose3D(0, 0.3, 1.4, DEG2RAD(-90.0), 0, DEG2RAD(-90.0 - 12))})
	{
		const auto f = r.render(pose, cam, noNoise(), rng);
		const auto* lm = findLandmark(f, "p");
		ASSERT_NE(lm, nullptr);
		const auto red = redPixels(bgr(f));
		ASSERT_GT(red.size(), 1000u);
		const auto found = imageCorners(red);
		const auto truth = w.landmarks[0].corners();
		for (int c = 0; c < 4; c++)
		{
			mrpt::img::TPixelCoordf p;
			ASSERT_TRUE(CWorldRenderer::projectPoint(pose, cam, truth[c], p));
			EXPECT_NEAR(lm->corners[c].x, p.x, 1e-3);
			EXPECT_NEAR(lm->corners[c].y, p.y, 1e-3);
			EXPECT_NEAR(found[c].x, p.x, 1.0) << "corner " << c;
			EXPECT_NEAR(found[c].y, p.y, 1.0) << "corner " << c;
		}
	}
}

TEST(CWorldRenderer, landmarkPixelSizeIsFocalTimesWidthOverDistance)
{
	const double Z = 3.0, W = 0.8, H = 0.5;
	TWorld w = wallWorld(Z);
	w.landmarks.push_back(redPoster("p", Z, 0.2, 0.2 - W, 1.0, H));
	const CWorldRenderer r(w);
	std::mt19937 rng(1);
	const auto f = r.render(lookingAlongX(0, 0, 1.2), camera(), noNoise(), rng);
	const auto red = redPixels(bgr(f));
	ASSERT_FALSE(red.empty());
	int u0 = 10000, u1 = -1, v0 = 10000, v1 = -1;
	for (const auto& p : red)
		u0 = std::min(u0, p.x), u1 = std::max(u1, p.x), v0 = std::min(v0, p.y),
		v1 = std::max(v1, p.y);
	EXPECT_NEAR(u1 - u0 + 1, kF * W / Z, 1.0);
	EXPECT_NEAR(v1 - v0 + 1, kF * H / Z, 1.0);
	ASSERT_EQ(f.landmarks.size(), 1u);
	EXPECT_NEAR(f.landmarks[0].visible_fraction, 1.0, 0.02);
}

TEST(CWorldRenderer, distortionMovesCornersAsProjectPoints)
{
	TWorld w = wallWorld(3);
	w.landmarks.push_back(redPoster("p", 3, 1.6, 0.9, 1.5, 0.5));  // top left
	const CWorldRenderer r(w);
	auto cam = camera();
	cam.setDistortionPlumbBob(-0.28, 0.09, 0.0012, -0.0008, -0.01);
	const CPose3D pose = lookingAlongX(0, 0, 1.2);
	std::mt19937 rng(1);
	const auto f = r.render(pose, cam, noNoise(), rng);
	const auto* lm = findLandmark(f, "p");
	ASSERT_NE(lm, nullptr);
	EXPECT_NEAR(lm->visible_fraction, 1.0, 0.03);

	// cv::projectPoints of the corners, from the optical frame.
	const auto truth = w.landmarks[0].corners();
	std::vector<cv::Point3d> pc;
	for (const auto& c : truth)
	{
		double x, y, z;
		pose.inverseComposePoint(c.x, c.y, c.z, x, y, z);
		pc.emplace_back(x, y, z);
	}
	const cv::Matx33d K(kF, 0, cam.cx(), 0, kF, cam.cy(), 0, 0, 1);
	const std::vector<double> D(cam.dist.begin(), cam.dist.begin() + 5);
	std::vector<cv::Point2d> expected, ideal;
	cv::projectPoints(
	    pc, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, expected);
	cv::projectPoints(
	    pc, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), ideal);

	const auto found = imageCorners(redPixels(bgr(f)));
	for (int c = 0; c < 4; c++)
	{
		// a real displacement, not a rounding effect
		EXPECT_GT(cv::norm(expected[c] - ideal[c]), 4.0);
		EXPECT_NEAR(lm->corners[c].x, expected[c].x, 1e-3);
		EXPECT_NEAR(lm->corners[c].y, expected[c].y, 1e-3);
		EXPECT_NEAR(found[c].x, expected[c].x, 1.0) << "corner " << c;
		EXPECT_NEAR(found[c].y, expected[c].y, 1.0) << "corner " << c;
	}
}

TEST(CWorldRenderer, visibleFraction)
{
	auto fractionOf = [](const TWorld& w, const CPose3D& pose)
	{
		const CWorldRenderer r(w);
		std::mt19937 rng(1);
		const auto f = r.render(pose, camera(), noNoise(), rng);
		const auto* lm = findLandmark(f, "p");
		return lm ? lm->visible_fraction : 0.0;
	};
	const CPose3D pose = lookingAlongX(0, 0, 1.2);
	TWorld w = wallWorld(4);
	w.landmarks.push_back(redPoster("p", 4, 0.5, -0.5, 0.8, 0.8));
	EXPECT_NEAR(fractionOf(w, pose), 1.0, 0.02);

	// A closer wall hides the y > 0 half: rays with y/x > 0.
	TWorld occluded = w;
	occluded.walls.push_back(wall(2, 0, 2, 3, {0, 0, 200}));
	EXPECT_NEAR(fractionOf(occluded, pose), 0.5, 0.02);

	// Centre of the poster on the left image border (u = -0.5):
	// X/Z = -(cx + 0.5) / f, X = -y.
	const double yc = 4 * (camera().cx() + 0.5) / kF;
	TWorld border = wallWorld(4);
	border.landmarks.push_back(redPoster("p", 4, yc + 0.5, yc - 0.5, 0.8, 0.8));
	EXPECT_NEAR(fractionOf(border, pose), 0.5, 0.02);

	// Behind the camera: not listed.
	EXPECT_EQ(fractionOf(w, lookingAlongX(0, 0, 1.2, 180)), 0.0);
	// Seen from behind (through the back of its wall): not listed either.
	EXPECT_EQ(fractionOf(w, lookingAlongX(8, 0, 1.2, 180)), 0.0);
}

TEST(CWorldRenderer, landmarksAreSeenFromTheFrontOnly)
{
	TWorld w;
	w.landmarks.push_back(redPoster("p", 4, 0.5, -0.5, 0.8, 0.8));
	w.updateBounds();
	const CWorldRenderer r(w);
	std::mt19937 rng(1);
	const auto front =
	    r.render(lookingAlongX(0, 0, 1.2), camera(), noNoise(), rng);
	const auto back =
	    r.render(lookingAlongX(8, 0, 1.2, 180), camera(), noNoise(), rng);
	EXPECT_GT(redPixels(bgr(front)).size(), 10000u);
	EXPECT_TRUE(redPixels(bgr(back)).empty());
	EXPECT_TRUE(back.landmarks.empty());
}

TEST(CWorldRenderer, nearerWallHidesFartherOne)
{
	TWorld w;
	w.walls.push_back(wall(6, 3, 6, -3, {255, 0, 0}));      // far, red
	w.walls.push_back(wall(3, 0.5, 3, -0.5, {0, 0, 255}));  // near, blue
	w.updateBounds();
	std::mt19937 rng(1);
	const auto cam = camera();
	for (int order = 0; order < 2; order++)
	{
		if (order == 1)
			std::swap(w.walls[0], w.walls[1]);
		const CWorldRenderer r(w);
		const auto f = r.render(lookingAlongX(0, 0, 1.2), cam, noNoise(), rng);
		const cv::Vec3b centre = bgr(f).at<cv::Vec3b>(240, 320);
		EXPECT_GT(centre[0], 150);  // blue
		EXPECT_LT(centre[2], 30);
		// 0.5 m at 3 m = 83 px from the centre: 120 px is the far wall
		const cv::Vec3b side = bgr(f).at<cv::Vec3b>(240, 320 + 120);
		EXPECT_GT(side[2], 150);  // red
		EXPECT_LT(side[0], 30);
		// The near wall's edge: fx * 0.5 / 3 px right of cx.
		const double edge = cam.cx() + kF * 0.5 / 3;
		EXPECT_GT(
		    bgr(f).at<cv::Vec3b>(240, static_cast<int>(edge - 1))[0], 150);
		EXPECT_GT(
		    bgr(f).at<cv::Vec3b>(240, static_cast<int>(edge + 2))[2], 150);
	}
}

TEST(CWorldRenderer, gainOffsetAndLightGradient)
{
	TWorld w = wallWorld(2);  // fills the whole view
	std::mt19937 rng(1);
	const auto cam = camera();
	const CPose3D pose = lookingAlongX(0, 0, 1.2);
	const CWorldRenderer r(w);
	const double base = meanGrey(bgr(r.render(pose, cam, noNoise(), rng)));
	EXPECT_GT(base, 100);
	EXPECT_LT(base, 200);

	TFrameEffects fx = noNoise();
	fx.gain = 0.5;
	EXPECT_NEAR(meanGrey(bgr(r.render(pose, cam, fx, rng))), base * 0.5, 0.6);
	fx.gain = 1, fx.offset = 20;
	EXPECT_NEAR(meanGrey(bgr(r.render(pose, cam, fx, rng))), base + 20, 0.6);

	// world lighting multiplies too
	TWorld lit = w;
	lit.lighting.gain = 0.8;
	lit.lighting.offset = -10;
	const CWorldRenderer rl(lit);
	EXPECT_NEAR(
	    meanGrey(bgr(rl.render(pose, cam, noNoise(), rng))), base * 0.8 - 10,
	    0.6);

	// gradient 0.1 / m along x: the wall at x = 2 gets light 1.2
	TWorld grad = w;
	grad.lighting.gradient = 0.1;
	const CWorldRenderer rg(grad);
	EXPECT_NEAR(
	    meanGrey(bgr(rg.render(pose, cam, noNoise(), rng))), base * 1.2, 1.0);
	// ... and clipped to [0.2, 2]
	grad.lighting.gradient = -5;
	const CWorldRenderer rc(grad);
	EXPECT_NEAR(
	    meanGrey(bgr(rc.render(pose, cam, noNoise(), rng))), base * 0.2, 0.6);
}

TEST(CWorldRenderer, noiseBlurAndDeterminism)
{
	TWorld w = wallWorld(3);  // no saturated colour: noise is not clipped
	w.walls[0].look.texture = "concrete";
	const CWorldRenderer r(w);
	const auto cam = camera();
	const CPose3D pose = lookingAlongX(0, 0.2, 1.2, 10);
	TFrameEffects fx;
	fx.noise_std = 4;

	std::mt19937 a(42), b(42), c(43);
	const auto fa = r.render(pose, cam, fx, a);
	const auto fb = r.render(pose, cam, fx, b);
	const auto fc = r.render(pose, cam, fx, c);
	EXPECT_EQ(cv::norm(bgr(fa), bgr(fb), cv::NORM_INF), 0.0);
	EXPECT_GT(cv::norm(bgr(fa), bgr(fc), cv::NORM_L1), 0.0);

	// The noise has the requested standard deviation (no clipping here).
	std::mt19937 z(1);
	const auto clean = r.render(pose, cam, noNoise(), z);
	cv::Mat diff;
	bgr(fa).convertTo(diff, CV_32F);
	cv::Mat cleanF;
	bgr(clean).convertTo(cleanF, CV_32F);
	diff -= cleanF;
	cv::Scalar mean, sd;
	cv::meanStdDev(diff.reshape(1), mean, sd);
	EXPECT_NEAR(mean[0], 0, 0.05);
	EXPECT_NEAR(sd[0], 4.0, 0.15);

	// Motion blur is a horizontal box filter of that length.
	TFrameEffects blur = noNoise();
	blur.motion_blur_px = 9;
	const auto fbl = r.render(pose, cam, blur, z);
	cv::Mat expected;
	cv::blur(bgr(clean), expected, cv::Size(9, 1));
	EXPECT_EQ(cv::norm(bgr(fbl), expected, cv::NORM_INF), 0.0);
}

TEST(CWorldRenderer, badCameraThrows)
{
	const CWorldRenderer r(wallWorld(3));
	std::mt19937 rng(1);
	auto cam = camera();
	cam.setIntrinsicParamsFromValues(0, 0, 320, 240);
	EXPECT_THROW(r.render(CPose3D(), cam, {}, rng), std::invalid_argument);
	cam = camera();
	cam.distortion = mrpt::img::DistortionModel::kannala_brandt;
	cam.dist[0] = 0.1;
	EXPECT_THROW(r.render(CPose3D(), cam, {}, rng), std::invalid_argument);
}
