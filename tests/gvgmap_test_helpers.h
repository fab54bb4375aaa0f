/* gvgmap integration tests: running the apps, reading their outputs and
 * generating damaged inputs (helpers only; no test here). */
#pragma once

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/serialization/CSerializable.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace gvgmap::test
{
namespace fs = std::filesystem;

inline std::string appPath()
{
	return std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-build";
}
inline std::string pluginPath()
{
	return std::string(GVGMAP_BINARY_DIR) + "/lib/libgvgmap-plugin.so";
}
inline std::string senaRawlog()
{
	return GVGMAP_SENA_RAWLOG;
}
inline std::string sharedFile(const std::string& rel)
{
	return std::string(GVGMAP_SHARED_DIR) + "/" + rel;
}

/** The outputs gvgmap-build writes into its --out folder. */
inline const std::vector<std::string>& outputNames()
{
	static const std::vector<std::string> names = {
	    "map.gvgmap", "map.json",         "map.graph",  "map.3Dscene",
	    "map.png",    "annotated.rawlog", "report.json"};
	return names;
}

/** A fresh folder GVGMAP_BINARY_DIR/test-output/<tag> (kept after the test
 * for inspection, wiped when the test runs again). */
inline std::string freshDir(const std::string& tag)
{
	const fs::path p = fs::path(GVGMAP_BINARY_DIR) / "test-output" / tag;
	std::error_code ec;
	fs::remove_all(p, ec);
	fs::create_directories(p);
	return p.string();
}

/** Single-quotes a word for /bin/sh. */
inline std::string shellQuote(const std::string& s)
{
	std::string o = "'";
	for (char c : s)
		o += c == '\'' ? std::string("'\\''") : std::string(1, c);
	return o + "'";
}

inline std::string readText(const std::string& path)
{
	std::ifstream f(path, std::ios::binary);
	std::ostringstream o;
	o << f.rdbuf();
	return o.str();
}

inline void writeText(const std::string& path, const std::string& text)
{
	std::ofstream f(path, std::ios::binary);
	f << text;
}

inline std::vector<std::string> splitLines(const std::string& text)
{
	std::vector<std::string> lines;
	std::istringstream is(text);
	for (std::string l; std::getline(is, l);)
		lines.push_back(l);
	return lines;
}

inline bool contains(const std::string& s, const std::string& what)
{
	return s.find(what) != std::string::npos;
}

inline size_t countOf(const std::string& s, const std::string& what)
{
	size_t n = 0;
	for (size_t p = s.find(what); p != std::string::npos;
	     p = s.find(what, p + what.size()))
		n++;
	return n;
}

/** What a run of a program left: exit code (-1 if it did not exit
 * normally), the signal that killed it (0 if none), stdout and stderr. */
struct TRun
{
	int exitCode = -1;
	int signal = 0;
	std::string out, err;
};

/** Limits of every program run by the tests: a runaway run must fail the
 * test, not eat the machine. */
constexpr int kRunTimeoutS = 300;
constexpr long kRunMemoryKiB = 4L * 1024 * 1024;
/** Exit code of coreutils timeout(1) when the time limit was hit. */
constexpr int kTimedOut = 124;

/** Runs `command` (already shell-quoted) through /bin/sh, capturing stdout
 * and stderr into files of `dir`, under kRunTimeoutS / kRunMemoryKiB. */
inline TRun runShell(const std::string& command, const std::string& dir)
{
	const std::string outFile = dir + "/cmd.stdout",
	                  errFile = dir + "/cmd.stderr";
	const std::string full = "ulimit -v " + std::to_string(kRunMemoryKiB) +
	                         "; timeout -k 5 " + std::to_string(kRunTimeoutS) +
	                         " " + command + " >" + shellQuote(outFile) +
	                         " 2>" + shellQuote(errFile) + " </dev/null";
	const int status = std::system(full.c_str());
	TRun r;
	if (status != -1 && WIFEXITED(status))
		r.exitCode = WEXITSTATUS(status);
	// sh reports a child killed by a signal as 128+N:
	if (r.exitCode > 128 && r.exitCode < 128 + 64)
		r.signal = r.exitCode - 128;
	if (status != -1 && WIFSIGNALED(status))
		r.signal = WTERMSIG(status);
	r.out = readText(outFile);
	r.err = readText(errFile);
	EXPECT_NE(r.exitCode, kTimedOut)
	    << "timed out after " << kRunTimeoutS << " s: " << command;
	return r;
}

/** The app must be at least as new as the libraries it links: building only
 * the test_integration target relinks the libraries but not gvgmap-build,
 * and an app built against older headers misreads the library's objects. */
inline void expectAppIsCurrent()
{
	static const bool checked = []
	{
		std::error_code ec;
		const auto app = fs::last_write_time(appPath(), ec);
		const auto lib = fs::last_write_time(
		    std::string(GVGMAP_BINARY_DIR) + "/lib/libgvgmap-mapping.so", ec);
		EXPECT_FALSE(ec) << appPath() << " not built";
		EXPECT_GE(app, lib) << appPath()
		                    << " is older than libgvgmap-mapping.so: rebuild "
		                       "everything (cmake --build, no --target)";
		return true;
	}();
	(void)checked;
}

/** Runs gvgmap-build with the given (unquoted) arguments. */
inline TRun runApp(const std::vector<std::string>& args, const std::string& dir)
{
	expectAppIsCurrent();
	std::string cmd = shellQuote(appPath());
	for (const auto& a : args)
		cmd += " " + shellQuote(a);
	return runShell(cmd, dir);
}

/** --input FILE --out DIR --quiet; stdout/stderr are kept in
 * `captureDir` (default: DIR's parent). */
inline TRun buildMap(
    const std::string& input, const std::string& outDir,
    const std::vector<std::string>& extra = {}, std::string captureDir = {})
{
	std::vector<std::string> args = {
	    "--input", input, "--out", outDir, "--quiet"};
	args.insert(args.end(), extra.begin(), extra.end());
	if (captureDir.empty())
		captureDir = fs::path(outDir).parent_path().string();
	return runApp(args, captureDir);
}

/** Files named *.tmp in a folder. */
inline std::vector<std::string> tmpFilesIn(const std::string& dir)
{
	std::vector<std::string> v;
	std::error_code ec;
	for (const auto& e : fs::directory_iterator(dir, ec))
		if (e.path().extension() == ".tmp")
			v.push_back(e.path().filename().string());
	return v;
}

/** RFC 3629 UTF-8 (what RFC 8259 requires of a JSON text). */
inline bool isValidUtf8(const std::string& s)
{
	for (size_t i = 0; i < s.size();)
	{
		const auto c = static_cast<unsigned char>(s[i]);
		size_t n = 0;
		uint32_t cp = 0;
		if (c < 0x80)
		{
			i++;
			continue;
		}
		else if ((c & 0xE0) == 0xC0)
			n = 1, cp = c & 0x1F;
		else if ((c & 0xF0) == 0xE0)
			n = 2, cp = c & 0x0F;
		else if ((c & 0xF8) == 0xF0)
			n = 3, cp = c & 0x07;
		else
			return false;
		if (i + n >= s.size())
			return false;
		for (size_t k = 1; k <= n; k++)
		{
			const auto d = static_cast<unsigned char>(s[i + k]);
			if ((d & 0xC0) != 0x80)
				return false;
			cp = (cp << 6) | (d & 0x3F);
		}
		const uint32_t minCp[] = {0, 0x80, 0x800, 0x10000};
		if (cp < minCp[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
			return false;
		i += n + 1;
	}
	return true;
}

// ---- A tiny reader of the flat JSON gvgmap-build writes -----------------

/** Decodes the JSON string starting at text[p] == '"'; p ends after it. */
inline std::optional<std::string> jsonStringAt(
    const std::string& text, size_t& p)
{
	if (p >= text.size() || text[p] != '"')
		return std::nullopt;
	std::string s;
	for (p++; p < text.size(); p++)
	{
		const char c = text[p];
		if (c == '"')
		{
			p++;
			return s;
		}
		if (c != '\\')
		{
			s += c;
			continue;
		}
		if (++p >= text.size())
			return std::nullopt;
		switch (text[p])
		{
			case 'n':
				s += '\n';
				break;
			case 'r':
				s += '\r';
				break;
			case 't':
				s += '\t';
				break;
			case 'u':
				if (p + 4 >= text.size())
					return std::nullopt;
				s += static_cast<char>(
				    std::stoi(text.substr(p + 1, 4), nullptr, 16));
				p += 4;
				break;
			default:
				s += text[p];
		}
	}
	return std::nullopt;
}

/** Raw text of a number / true / false / null member. */
inline std::optional<std::string> jsonRaw(
    const std::string& json, const std::string& key)
{
	const std::regex re(
	    "\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+|true|false|null)");
	std::smatch m;
	if (!std::regex_search(json, m, re))
		return std::nullopt;
	return m[1].str();
}

inline std::optional<double> jsonNumber(
    const std::string& json, const std::string& key)
{
	const auto r = jsonRaw(json, key);
	if (!r || *r == "true" || *r == "false" || *r == "null")
		return std::nullopt;
	return std::stod(*r);
}

inline std::optional<bool> jsonBool(
    const std::string& json, const std::string& key)
{
	const auto r = jsonRaw(json, key);
	if (!r || (*r != "true" && *r != "false"))
		return std::nullopt;
	return *r == "true";
}

inline std::optional<std::string> jsonString(
    const std::string& json, const std::string& key)
{
	const std::regex re("\"" + key + "\"\\s*:\\s*\"");
	std::smatch m;
	if (!std::regex_search(json, m, re))
		return std::nullopt;
	size_t p = static_cast<size_t>(m.position(0) + m.length(0)) - 1;
	return jsonStringAt(json, p);
}

/** The strings of an array member ("warnings": [...]). */
inline std::optional<std::vector<std::string>> jsonStringArray(
    const std::string& json, const std::string& key)
{
	const std::regex re("\"" + key + "\"\\s*:\\s*\\[");
	std::smatch m;
	if (!std::regex_search(json, m, re))
		return std::nullopt;
	size_t p = static_cast<size_t>(m.position(0) + m.length(0));
	std::vector<std::string> v;
	for (;;)
	{
		while (p < json.size() && std::isspace(json[p]))
			p++;
		if (p < json.size() && json[p] == ']')
			return v;
		auto s = jsonStringAt(json, p);
		if (!s)
			return std::nullopt;
		v.push_back(*s);
		while (p < json.size() && std::isspace(json[p]))
			p++;
		if (p < json.size() && json[p] == ',')
			p++;
	}
}

/** Structural check: balanced {} and [] outside strings, valid escapes,
 * one top-level object, nothing after it but blanks. */
inline bool jsonLooksComplete(const std::string& text)
{
	std::vector<char> stack;
	size_t p = 0;
	while (p < text.size() && std::isspace(text[p]))
		p++;
	if (p >= text.size() || text[p] != '{')
		return false;
	for (; p < text.size(); p++)
	{
		const char c = text[p];
		if (c == '"')
		{
			if (!jsonStringAt(text, p))
				return false;
			p--;
			continue;
		}
		if (c == '{' || c == '[')
			stack.push_back(c);
		else if (c == '}' || c == ']')
		{
			if (stack.empty() || stack.back() != (c == '}' ? '{' : '['))
				return false;
			stack.pop_back();
			if (stack.empty())
			{
				for (p++; p < text.size(); p++)
					if (!std::isspace(text[p]))
						return false;
				return true;
			}
		}
	}
	return false;
}

// ---- Rawlog bytes --------------------------------------------------------

/** Whole content of a file, gunzipped if it is gzipped. */
inline std::vector<uint8_t> decompress(const std::string& file)
{
	mrpt::io::CFileGZInputStream in(file);
	std::vector<uint8_t> all;
	std::vector<uint8_t> buf(1 << 16);
	for (size_t n;
	     (n = in.Read(buf.data(), buf.size())) > 0 && n <= buf.size();)
		all.insert(all.end(), buf.begin(), buf.begin() + n);
	return all;
}

/** End offsets of the top-level objects of an uncompressed rawlog. */
inline std::vector<size_t> objectEnds(const std::vector<uint8_t>& bytes)
{
	mrpt::io::CMemoryStream ms;
	ms.assignMemoryNotOwn(bytes.data(), bytes.size());
	auto arch = mrpt::serialization::archiveFrom(ms);
	std::vector<size_t> ends;
	while (ms.getPosition() < bytes.size())
	{
		mrpt::serialization::CSerializable::Ptr obj;
		arch >> obj;
		ends.push_back(static_cast<size_t>(ms.getPosition()));
	}
	return ends;
}

inline void writeBytes(
    const std::string& file, const uint8_t* data, size_t n, bool gzip)
{
	if (gzip)
	{
		mrpt::io::CFileGZOutputStream f(file);
		f.Write(data, n);
	}
	else
	{
		mrpt::io::CFileOutputStream f(file);
		f.Write(data, n);
	}
}

}  // namespace gvgmap::test
