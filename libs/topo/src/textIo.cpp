#include <gvgmap/topo/textIo.h>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace gvgmap::topo
{
// Shortest text that reads back to the same double; JSON has no NaN/inf.
std::string jsonNumber(double v)
{
	std::string o;
	if (!std::isfinite(v))
	{
		return "null";
	}
	if (v == 0)
		v = 0;  // no "-0"
	char buf[32];
	const auto r = std::to_chars(buf, buf + sizeof(buf), v);
	o.append(buf, r.ptr);
	return o;
}

std::string jsonQuote(const std::string& s)
{
	std::string o = "\"";
	for (const char ch : s)
	{
		const auto c = static_cast<unsigned char>(ch);
		switch (c)
		{
			case '"':
				o += "\\\"";
				break;
			case '\\':
				o += "\\\\";
				break;
			case '\n':
				o += "\\n";
				break;
			case '\r':
				o += "\\r";
				break;
			case '\t':
				o += "\\t";
				break;
			default:
				if (c < 0x20)
				{
					char buf[8];
					std::snprintf(buf, sizeof(buf), "\\u%04x", c);
					o += buf;
				}
				else
					o += ch;  // UTF-8 passes through
		}
	}
	o += '"';
	return o;
}

}  // namespace gvgmap::topo
