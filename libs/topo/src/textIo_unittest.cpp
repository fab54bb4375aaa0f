#include <gtest/gtest.h>
#include <gvgmap/topo/textIo.h>

using namespace gvgmap::topo;

TEST(textIo, jsonQuoteEscapesControlAndInvalidUtf8)
{
	EXPECT_EQ(jsonQuote("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
	EXPECT_EQ(jsonQuote("\x01"), "\"\\u0001\"");
	// Valid UTF-8 (e-acute) passes, a stray 0x8e byte becomes \u008e.
	EXPECT_EQ(jsonQuote("\xc3\xa9"), "\"\xc3\xa9\"");
	EXPECT_EQ(jsonQuote("x\x8ey"), "\"x\\u008ey\"");
	EXPECT_EQ(jsonQuote("\xc3"), "\"\\u00c3\"");  // truncated sequence
}

TEST(textIo, printableAndNumbers)
{
	EXPECT_EQ(printable("ok \x8e\x01"), "ok \\x8e\\x01");
	EXPECT_EQ(printable("\xc3\xa9"), "\xc3\xa9");
	EXPECT_EQ(jsonNumber(0.5), "0.5");
	EXPECT_EQ(jsonNumber(-0.0), "0");
	EXPECT_EQ(jsonNumber(1.0 / 0.0), "null");
}
