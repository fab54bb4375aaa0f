/* gvgmap: private helpers around mrpt::io::CFileGZInputStream, which reads
 * gzipped and plain files alike but hides zlib's errors: gzread()'s -1 on
 * corrupt data comes out as a huge size_t, and a truncated file just ends
 * early (zlib reports it through gzerror() only, out of reach). These
 * helpers turn both into errors: the first by checking Read()'s result, the
 * second by comparing, at the end of the data, the number of decompressed
 * bytes with the size recorded in the gzip trailer (RFC 1952 ISIZE, the
 * size modulo 2^32 of the last member: a file made of several concatenated
 * gzip members would be reported as damaged). */
#pragma once

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CStream.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gvgmap::obs::detail
{
/** Opens `path` or throws std::runtime_error("PATH: cannot open ..."). */
void openOrThrow(mrpt::io::CFileGZInputStream& in, const std::string& path);

/** What the file's gzip framing says about its decompressed size. */
struct TGzipTrailer
{
	bool isGzip = false;    //!< starts with the gzip magic bytes 1f 8b
	bool tooShort = false;  //!< shorter than a gzip header + trailer
	uint32_t isize = 0;     //!< decompressed size mod 2^32 (last 4 bytes)
	uint64_t fileSize = 0;  //!< bytes on disk
};
TGzipTrailer readGzipTrailer(const std::string& path);

/** How much of the file `bytes` (decompressed) bytes are, in [0, 1]; -1
 * when unknown (a gzip file of 4 GiB or more once decompressed). */
double readFraction(const TGzipTrailer& t, uint64_t bytes);

/** Empty when `decompressed` bytes is all the file should hold, else a
 * one-line reason. Plain (not gzipped) files are always complete. */
std::string checkComplete(const TGzipTrailer& t, uint64_t decompressed);

/** A read-only CStream over a CFileGZInputStream that throws
 * std::runtime_error when the compressed data is truncated or corrupt. */
class CCheckedGzStream : public mrpt::io::CStream
{
public:
	explicit CCheckedGzStream(const std::string& path);

	size_t Read(void* buf, size_t count) override;
	size_t Write(const void* buf, size_t count) override;
	uint64_t Seek(int64_t off, TSeekOrigin origin) override;
	uint64_t getTotalBytesCount() const override;
	uint64_t getPosition() const override;
	std::string getStreamDescription() const override;

	/** Call at the end of the data: empty if the whole file was read, else
	 * why it is truncated. */
	std::string endOfDataError() const
	{
		return checkComplete(m_trailer, m_bytes);
	}
	/** Share of the file read so far (readFraction()). */
	double fraction() const { return readFraction(m_trailer, m_bytes); }

private:
	mrpt::io::CFileGZInputStream m_in;
	std::string m_path;
	TGzipTrailer m_trailer;
	uint64_t m_bytes = 0;  //!< decompressed bytes read
};

/** Reads a gzipped or plain text file line by line. */
class CGzLineReader
{
public:
	explicit CGzLineReader(const std::string& path);

	/** Next line without its end-of-line ("\n" or "\r\n").
	 * \return false at the end of the file or on a read error (failed()). */
	bool getLine(std::string& line);
	/** 1-based number of the last line returned. */
	size_t lineNumber() const { return m_line; }
	/** The compressed stream ended in error (truncated, corrupt). */
	bool failed() const { return m_failed; }
	/** One-line reason when failed(). */
	const std::string& failure() const { return m_failure; }
	/** Share of the file read so far (readFraction()). */
	double fraction() const { return readFraction(m_trailer, m_bytes); }

private:
	bool fill();
	void fail(const std::string& why);

	mrpt::io::CFileGZInputStream m_in;
	std::vector<char> m_buf;
	size_t m_pos = 0, m_end = 0;
	size_t m_line = 0;
	bool m_eof = false, m_failed = false;
	std::string m_failure;
	TGzipTrailer m_trailer;
	uint64_t m_bytes = 0;  //!< decompressed bytes read
};

}  // namespace gvgmap::obs::detail
