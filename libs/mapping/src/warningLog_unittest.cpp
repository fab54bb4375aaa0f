/* TWarningLog: repeated warnings are counted, not all listed. */
#include <gtest/gtest.h>
#include <gvgmap/mapping/warningLog.h>

using gvgmap::mapping::TWarningLog;

TEST(TWarningLog, kindBlanksEveryNumber)
{
	EXPECT_EQ(
	    TWarningLog::kindOf(
	        "f2.log:5648: ODOM timestamp 0.000000 goes backwards (previous "
	        "939.764)"),
	    "f#.log:#: ODOM timestamp # goes backwards (previous #)");
	EXPECT_EQ(TWarningLog::kindOf("object #12: 3. x"), "object ##: #. x");
	EXPECT_EQ(TWarningLog::kindOf(""), "");
}

TEST(TWarningLog, keepsTheFirstFiveOfAKindAndCountsTheRest)
{
	TWarningLog log;
	const auto backwards = [](int line)
	{
		return "a.log:" + std::to_string(line) +
		       ": ODOM timestamp 0.000000 goes backwards (previous " +
		       std::to_string(line) + ".5)";
	};
	for (int line = 10; line < 30; line++)
	{
		log.add(backwards(line));
		if (line == 12)
			log.add("a.log: object #3: scan without any valid range");
	}
	EXPECT_EQ(log.count(), 21u);
	const std::vector<std::string> expected = {
	    backwards(10),
	    backwards(11),
	    backwards(12),
	    "a.log: object #3: scan without any valid range",
	    backwards(13),
	    backwards(14),
	    "15 more warnings like: " + backwards(10)};
	EXPECT_EQ(log.lines(), expected);
}

TEST(TWarningLog, fewWarningsAreListedAsTheyCame)
{
	TWarningLog log;
	log.add("x: line 1: a");
	log.add("x: line 2: b");
	EXPECT_EQ(
	    log.lines(),
	    (std::vector<std::string>{"x: line 1: a", "x: line 2: b"}));
	EXPECT_EQ(log.count(), 2u);
}
