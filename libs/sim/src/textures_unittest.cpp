#include <gtest/gtest.h>
#include <gvgmap/sim/textures.h>

#include <opencv2/imgproc.hpp>

#include <stdexcept>

using gvgmap::sim::CTextureLibrary;
using gvgmap::sim::makeTexture;
using gvgmap::sim::textureNames;

namespace
{
/** Normalised cross-correlation of the grey levels. */
double ncc(const cv::Mat& a, const cv::Mat& b)
{
	cv::Mat ga, gb;
	cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
	cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
	ga.convertTo(ga, CV_64F);
	gb.convertTo(gb, CV_64F);
	ga -= cv::mean(ga)[0];
	gb -= cv::mean(gb)[0];
	return ga.dot(gb) / std::sqrt(ga.dot(ga) * gb.dot(gb));
}
}  // namespace

TEST(textures, everyNameIsDeterministicAndTextured)
{
	ASSERT_EQ(textureNames().size(), 11u);
	for (const auto& name : textureNames())
	{
		const cv::Mat a = makeTexture(name, 5), b = makeTexture(name, 5);
		EXPECT_EQ(a.type(), CV_8UC3) << name;
		EXPECT_EQ(a.rows, 256) << name;
		EXPECT_EQ(a.cols, 256) << name;
		EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << name;
		cv::Scalar mean, sd;
		cv::meanStdDev(a.reshape(1), mean, sd);
		EXPECT_GT(sd[0], 0.5) << name << " is flat";
		EXPECT_GT(mean[0], 60) << name << " is too dark to be an albedo";
		EXPECT_EQ(makeTexture(name, 5, 64).rows, 64) << name;
	}
}

TEST(textures, postersDifferBetweenSeeds)
{
	for (uint32_t s = 1; s < 8; s++)
	{
		const double c =
		    ncc(makeTexture("poster", s), makeTexture("poster", s + 100));
		EXPECT_LT(c, 0.5) << "seeds " << s << " and " << s + 100;
	}
	// and so do the others that carry a seed-dependent layout
	EXPECT_GT(
	    cv::norm(makeTexture("door", 1), makeTexture("door", 2), cv::NORM_L1),
	    0);
	EXPECT_GT(
	    cv::norm(
	        makeTexture("notice_board", 1), makeTexture("notice_board", 2),
	        cv::NORM_L1),
	    0);
}

TEST(textures, plainIsFaint)
{
	cv::Scalar mean, sd;
	cv::meanStdDev(makeTexture("plain", 3).reshape(1), mean, sd);
	EXPECT_LT(sd[0], 5);
	EXPECT_GT(mean[0], 220);
}

TEST(textures, windowPanesAreBright)
{
	const cv::Mat w = makeTexture("window", 1);
	// a pane, away from the frame and mullions
	const cv::Scalar m = cv::mean(w(cv::Rect(150, 170, 60, 60)));
	EXPECT_GT((m[0] + m[1] + m[2]) / 3, 220);
}

TEST(textures, unknownNameThrowsNamingIt)
{
	try
	{
		makeTexture("marble", 1);
		FAIL() << "no exception";
	}
	catch (const std::invalid_argument& e)
	{
		EXPECT_NE(std::string(e.what()).find("marble"), std::string::npos);
	}
	EXPECT_THROW(makeTexture("plain", 1, 4), std::invalid_argument);
}

TEST(textures, libraryMakesEachTextureOnce)
{
	CTextureLibrary lib(64);
	const cv::Mat& a = lib.get("brick", 3);
	const cv::Mat& b = lib.get("brick", 3);
	EXPECT_EQ(&a, &b);
	EXPECT_EQ(lib.count(), 1u);
	const cv::Mat& c = lib.get("brick", 4);
	EXPECT_NE(&a, &c);
	EXPECT_EQ(lib.count(), 2u);
	EXPECT_EQ(a.rows, 64);
	EXPECT_EQ(cv::norm(a, makeTexture("brick", 3, 64), cv::NORM_INF), 0.0);
	EXPECT_THROW(lib.get("nope", 1), std::invalid_argument);
}
