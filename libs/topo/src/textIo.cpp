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

namespace
{
// Length of the valid UTF-8 sequence starting at s[i], 0 if invalid.
size_t utf8Length(const std::string& s, size_t i)
{
	const auto c = static_cast<unsigned char>(s[i]);
	const size_t n = c >= 0xF0 && c <= 0xF4  ? 4
	                 : c >= 0xE0             ? 3
	                 : c >= 0xC2 && c < 0xE0 ? 2
	                                         : 0;
	if (n == 0 || (c >= 0xF0 && c > 0xF4) || i + n > s.size())
		return 0;
	for (size_t k = 1; k < n; k++)
		if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80)
			return 0;
	return n;
}
}  // namespace

std::string jsonQuote(const std::string& s)
{
	std::string o = "\"";
	char buf[8];
	for (size_t i = 0; i < s.size(); i++)
	{
		const auto c = static_cast<unsigned char>(s[i]);
		if (c == '"')
			o += "\\\"";
		else if (c == '\\')
			o += "\\\\";
		else if (c == '\n')
			o += "\\n";
		else if (c == '\r')
			o += "\\r";
		else if (c == '\t')
			o += "\\t";
		else if (c < 0x20 || c == 0x7F)
		{
			std::snprintf(buf, sizeof(buf), "\\u%04x", c);
			o += buf;
		}
		else if (c < 0x80)
			o += s[i];
		else if (const size_t n = utf8Length(s, i); n > 0)
		{
			o.append(s, i, n);  // valid UTF-8 passes through
			i += n - 1;
		}
		else
		{
			// A stray byte (e.g. garbage read from a corrupt file): keep it
			// visible as its Latin-1 code point so the JSON stays valid.
			std::snprintf(buf, sizeof(buf), "\\u%04x", c);
			o += buf;
		}
	}
	o += '"';
	return o;
}

std::string printable(const std::string& s)
{
	std::string o;
	char buf[8];
	for (size_t i = 0; i < s.size(); i++)
	{
		const auto c = static_cast<unsigned char>(s[i]);
		if (c >= 0x20 && c < 0x7F)
			o += s[i];
		else if (const size_t n = c >= 0x80 ? utf8Length(s, i) : 0; n > 0)
		{
			o.append(s, i, n);
			i += n - 1;
		}
		else
		{
			std::snprintf(buf, sizeof(buf), "\\x%02x", c);
			o += buf;
		}
	}
	return o;
}

}  // namespace gvgmap::topo
