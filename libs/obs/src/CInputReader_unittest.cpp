#include <gtest/gtest.h>
#include <gvgmap/obs/readers.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "unittest_helpers.h"

using gvgmap::obs::accumulateOdometry;
using gvgmap::obs::isPossiblePose;
using gvgmap::obs::openInput;
using gvgmap::obs::TInputItem;

namespace
{
void writeText(const std::string& file, const std::string& text)
{
	std::ofstream f(file, std::ios::binary);
	f << text;
}
}  // namespace

TEST(openInput, choosesTheReaderByExtensionAndContent)
{
	gvgmap::obs::test::TempDir dir("open1");
	const std::string carmenText = "ODOM 1 2 0.5 0 0 0 5.0 h 5.0\n";
	writeText(dir.file("a.log"), carmenText);
	writeText(dir.file("noext"), "# a comment\n" + carmenText);
	{
		mrpt::io::CFileGZOutputStream f(dir.file("b.log.gz"));
		f.Write(carmenText.data(), carmenText.size());
	}
	for (const char* name : {"c.rawlog", "c.bin"})
	{
		mrpt::io::CFileGZOutputStream f(dir.file(name));
		auto arch = mrpt::serialization::archiveFrom(f);
		auto s = mrpt::obs::CObservation2DRangeScan::Create();
		arch << *s;
	}

	for (const char* name : {"a.log", "b.log.gz", "noext"})
	{
		auto r = openInput(dir.file(name));
		ASSERT_TRUE(r);
		EXPECT_EQ(r->formatName(), "carmen") << name;
		EXPECT_EQ(r->path(), dir.file(name));
		gvgmap::obs::TInputItem it;
		ASSERT_TRUE(r->next(it)) << name;
		EXPECT_EQ(it.obs->sensorLabel, "ODOM");
		EXPECT_FALSE(r->next(it));
		EXPECT_EQ(r->itemsRead(), 1u);
	}
	for (const char* name : {"c.rawlog", "c.bin"})
	{
		auto r = openInput(dir.file(name));
		ASSERT_TRUE(r);
		EXPECT_EQ(r->formatName(), "rawlog") << name;
		gvgmap::obs::TInputItem it;
		ASSERT_TRUE(r->next(it)) << name;
		EXPECT_TRUE(
		    std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		        it.obs));
		EXPECT_FALSE(r->next(it));
		EXPECT_FALSE(r->partial());
	}
}

TEST(openInput, missingFileThrowsWithThePath)
{
	for (const std::string path :
	     {"/nonexistent/x.rawlog", "/nonexistent/y.log.gz", "/nonexistent/z"})
	{
		try
		{
			openInput(path);
			FAIL() << "no exception for " << path;
		}
		catch (const std::runtime_error& e)
		{
			EXPECT_EQ(
			    std::string(e.what()), path + ": cannot open (no such file)");
		}
	}
	gvgmap::obs::test::TempDir dir("open2");
	EXPECT_THROW(openInput(dir.path().string()), std::runtime_error);
}

TEST(openInput, firstLine)
{
	EXPECT_EQ(gvgmap::obs::firstLine("abc  \ndef\n"), "abc");
	EXPECT_EQ(gvgmap::obs::firstLine("one"), "one");
	EXPECT_EQ(gvgmap::obs::firstLine(""), "");
}

TEST(accumulateOdometry, impossibleReadingsLeaveTheOdometryAsItWas)
{
	using mrpt::poses::CPose2D;
	CPose2D odo(1, 2, 0.5);
	TInputItem it;
	it.hasOdometryIncrement = true;
	it.odometryIncrement = CPose2D(0.5, 0, 0);
	EXPECT_TRUE(accumulateOdometry(it, odo));
	EXPECT_NEAR(odo.x(), 1 + 0.5 * std::cos(0.5), 1e-12);
	const CPose2D good = odo;
	// A corrupt action: an increment of 1e30 m or NaN.
	for (const CPose2D& bad :
	     {CPose2D(1e30, 0, 0), CPose2D(std::nan(""), 0, 0),
	      CPose2D(0, 0, std::nan(""))})
	{
		it.odometryIncrement = bad;
		EXPECT_FALSE(accumulateOdometry(it, odo));
		EXPECT_EQ(odo, good);
	}
	// Absolute odometry (CARMEN laser lines) beyond 100 km.
	TInputItem abs;
	abs.hasOdometry = true;
	abs.odometry = {2e5, 0, 0};
	EXPECT_FALSE(accumulateOdometry(abs, odo));
	EXPECT_EQ(odo, good);
	abs.odometry = {9e4, -3, 1};
	EXPECT_TRUE(accumulateOdometry(abs, odo));
	EXPECT_EQ(odo, CPose2D(9e4, -3, 1));
	EXPECT_FALSE(
	    isPossiblePose({0, std::numeric_limits<double>::infinity(), 0}));
}

TEST(openInput, progressIsTheShareOfTheFileRead)
{
	gvgmap::obs::test::TempDir dir("progress");
	std::string text;
	for (int i = 0; i < 4000; i++)
		text += "ODOM 1 2 0.5 0 0 0 " + std::to_string(5 + i) + ".0 h 5.0\n";
	writeText(dir.file("a.log"), text);
	{
		mrpt::io::CFileGZOutputStream f(dir.file("a.log.gz"));
		f.Write(text.data(), text.size());
	}
	{
		mrpt::io::CFileGZOutputStream f(dir.file("c.rawlog"));
		auto arch = mrpt::serialization::archiveFrom(f);
		for (int i = 0; i < 100; i++)
			arch << *mrpt::obs::CObservation2DRangeScan::Create();
	}
	gvgmap::obs::TInputItem it;
	for (const char* name : {"a.log", "a.log.gz"})
	{
		// Lines are read 64 KiB at a time: the first line brings one block.
		auto r = openInput(dir.file(name));
		EXPECT_EQ(r->progress(), 0.0) << name;
		ASSERT_TRUE(r->next(it));
		EXPECT_NEAR(r->progress(), 65536.0 / double(text.size()), 1e-12);
		while (r->next(it))
			;
		EXPECT_EQ(r->itemsRead(), 4000u);
		EXPECT_EQ(r->progress(), 1.0) << name;
	}
	auto r = openInput(dir.file("c.rawlog"));
	for (int i = 0; i < 50; i++)
		ASSERT_TRUE(r->next(it));
	EXPECT_NEAR(r->progress(), 0.5, 0.01);  // objects of one size
	while (r->next(it))
		;
	EXPECT_FALSE(r->partial()) << r->error();
	EXPECT_EQ(r->progress(), 1.0);
}
