#include "gz_streams.h"

#include <mrpt/system/filesystem.h>

#include <fstream>
#include <functional>
#include <stdexcept>

namespace gvgmap::obs::detail
{
namespace
{
// gzread() returns int -1 on a zlib error; CFileGZInputStream::Read() casts
// it to size_t.
constexpr size_t kGzError = static_cast<size_t>(-1);
constexpr const char* kCorrupt = "corrupt compressed data (gzip read error)";
}  // namespace

TGzipTrailer readGzipTrailer(const std::string& path)
{
	TGzipTrailer t;
	std::ifstream f(path, std::ios::binary);
	f.seekg(0, std::ios::end);
	const auto size = static_cast<long long>(f.tellg());
	t.fileSize = size > 0 ? static_cast<uint64_t>(size) : 0;
	f.seekg(0, std::ios::beg);
	unsigned char magic[2] = {0, 0};
	if (!f.read(reinterpret_cast<char*>(magic), 2))
		return t;
	t.isGzip = magic[0] == 0x1f && magic[1] == 0x8b;
	if (!t.isGzip)
		return t;
	if (size < 18)  // 10-byte header + 8-byte trailer
	{
		t.tooShort = true;
		return t;
	}
	unsigned char b[4];
	f.seekg(-4, std::ios::end);
	if (!f.read(reinterpret_cast<char*>(b), 4))
	{
		t.tooShort = true;
		return t;
	}
	t.isize = uint32_t(b[0]) | (uint32_t(b[1]) << 8) | (uint32_t(b[2]) << 16) |
	          (uint32_t(b[3]) << 24);
	return t;
}

double readFraction(const TGzipTrailer& t, uint64_t bytes)
{
	const uint64_t total = t.isGzip ? t.isize : t.fileSize;
	if (total == 0 || bytes > total)
		return -1;
	return static_cast<double>(bytes) / static_cast<double>(total);
}

std::string checkComplete(const TGzipTrailer& t, uint64_t decompressed)
{
	if (!t.isGzip)
		return {};
	if (t.tooShort)
		return "truncated gzip file (shorter than its framing)";
	if (static_cast<uint32_t>(decompressed & 0xffffffffu) == t.isize)
		return {};
	return "truncated or corrupt gzip data: the stream ended after " +
	       std::to_string(decompressed) +
	       " decompressed bytes, its trailer says " + std::to_string(t.isize);
}

void openOrThrow(mrpt::io::CFileGZInputStream& in, const std::string& path)
{
	if (mrpt::system::directoryExists(path))
		throw std::runtime_error(path + ": cannot open: it is a directory");
	std::string msg;
	if (!mrpt::system::fileExists(path) || !in.open(path, std::ref(msg)))
		throw std::runtime_error(
		    path + ": cannot open" +
		    (msg.empty() ? std::string(" (no such file)") : ": " + msg));
}

CCheckedGzStream::CCheckedGzStream(const std::string& path) : m_path(path)
{
	openOrThrow(m_in, path);
	m_trailer = readGzipTrailer(path);
}

size_t CCheckedGzStream::Read(void* buf, size_t count)
{
	const size_t n = m_in.Read(buf, count);
	if (n == kGzError)
		throw std::runtime_error(
		    "corrupt or truncated compressed data (gzip read error)");
	m_bytes += n;
	return n;
}

size_t CCheckedGzStream::Write(const void*, size_t)
{
	throw std::runtime_error("CCheckedGzStream is read-only");
}

uint64_t CCheckedGzStream::Seek(int64_t, TSeekOrigin)
{
	throw std::runtime_error("CCheckedGzStream cannot seek");
}

uint64_t CCheckedGzStream::getTotalBytesCount() const
{
	return m_in.getTotalBytesCount();
}

uint64_t CCheckedGzStream::getPosition() const
{
	return m_in.getPosition();
}

std::string CCheckedGzStream::getStreamDescription() const
{
	return "file '" + m_path + "'";
}

CGzLineReader::CGzLineReader(const std::string& path) : m_buf(1 << 16)
{
	openOrThrow(m_in, path);
	m_trailer = readGzipTrailer(path);
}

void CGzLineReader::fail(const std::string& why)
{
	m_failed = true;
	m_failure = why;
	m_eof = true;
}

bool CGzLineReader::fill()
{
	if (m_eof)
		return false;
	const size_t n = m_in.Read(m_buf.data(), m_buf.size());
	if (n == kGzError)
	{
		fail(kCorrupt);
		return false;
	}
	if (n == 0)
	{
		m_eof = true;
		if (const auto why = checkComplete(m_trailer, m_bytes); !why.empty())
			fail(why);
		return false;
	}
	m_bytes += n;
	m_pos = 0;
	m_end = n;
	return true;
}

bool CGzLineReader::getLine(std::string& line)
{
	line.clear();
	bool gotAny = false;
	for (;;)
	{
		if (m_pos >= m_end && !fill())
		{
			// A last line without '\n' still counts, unless the data was
			// damaged: then the caller sees failed() and no half line.
			if (gotAny && !m_failed)
				break;
			return false;
		}
		gotAny = true;
		const char* b = m_buf.data() + m_pos;
		const char* e = m_buf.data() + m_end;
		const char* nl = b;
		while (nl < e && *nl != '\n')
			++nl;
		line.append(b, nl);
		m_pos += static_cast<size_t>(nl - b);
		if (nl < e)
		{
			m_pos++;  // skip '\n'
			break;
		}
	}
	if (!line.empty() && line.back() == '\r')
		line.pop_back();
	m_line++;
	return true;
}

}  // namespace gvgmap::obs::detail
