/* gvgmap-build stopped with Ctrl-C (SIGINT) while reading a long log: the
 * part read so far is still mapped and written, the report says why. */
#include <fcntl.h>
#include <gtest/gtest.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/registerAllClasses.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
/** fork/exec of gvgmap-build, stderr into `errFile`. */
pid_t spawnApp(const std::vector<std::string>& args, const std::string& errFile)
{
	std::vector<std::string> argv = {appPath()};
	argv.insert(argv.end(), args.begin(), args.end());
	const pid_t pid = ::fork();
	if (pid != 0)
		return pid;
	// Child: only async-signal-safe calls from here on.
	const int fd = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
	if (fd >= 0)
	{
		::dup2(fd, STDERR_FILENO);
		::close(fd);
	}
	const int null = ::open("/dev/null", O_RDWR);
	if (null >= 0)
	{
		::dup2(null, STDIN_FILENO);
		::dup2(null, STDOUT_FILENO);
		::close(null);
	}
	// The test runner may ignore SIGINT; the app must get the default.
	::signal(SIGINT, SIG_DFL);
	const rlimit mem{
	    static_cast<rlim_t>(kRunMemoryKiB) * 1024,
	    static_cast<rlim_t>(kRunMemoryKiB) * 1024};
	::setrlimit(RLIMIT_AS, &mem);
	std::vector<char*> cargv;
	for (auto& a : argv)
		cargv.push_back(a.data());
	cargv.push_back(nullptr);
	::execv(cargv[0], cargv.data());
	::_exit(127);
}

/** Bytes in the regular files of `dir` (0 if it does not exist yet). */
uintmax_t bytesIn(const std::string& dir)
{
	std::error_code ec;
	uintmax_t n = 0;
	for (const auto& f : fs::directory_iterator(dir, ec))
		if (f.is_regular_file(ec))
			n += f.file_size(ec);
	return n;
}

/** Waits up to `timeout` for the child; kills it after that.
 * \return waitpid status, or -1 on timeout. */
int waitFor(pid_t pid, std::chrono::seconds timeout)
{
	const auto until = std::chrono::steady_clock::now() + timeout;
	int status = 0;
	while (std::chrono::steady_clock::now() < until)
	{
		const pid_t r = ::waitpid(pid, &status, WNOHANG);
		if (r == pid)
			return status;
		std::this_thread::sleep_for(std::chrono::milliseconds(50));
	}
	::kill(pid, SIGKILL);
	::waitpid(pid, &status, 0);
	return -1;
}
}  // namespace

TEST(GvgmapBuildInterrupt, sigintWritesAPartialMap)
{
	const std::string input =
	    sharedFile("datasets/carmen/freiburg-079-corrected.log.gz");
	if (!fs::exists(input))
		GTEST_SKIP() << input << " not found (../shared): test skipped";
	gvgmap::topo::registerAllClasses();
	expectAppIsCurrent();
	const std::string dir = freshDir("interrupt_freiburg079");
	const std::string out = dir + "/out", errFile = dir + "/stderr.txt";
	const pid_t pid =
	    spawnApp({"--input", input, "--out", out, "--quiet"}, errFile);
	ASSERT_GT(pid, 0);
	// Interrupted once it is reading: its output folder holds data (the
	// handler is installed before the folder is made). A fixed delay is
	// not enough: on a quiet machine the whole log took less than the 1 s
	// this test used to wait.
	const auto reading = std::chrono::steady_clock::now();
	while (bytesIn(out) == 0 && std::chrono::steady_clock::now() - reading <
	                                std::chrono::seconds(60))
		std::this_thread::sleep_for(std::chrono::milliseconds(2));
	ASSERT_GT(bytesIn(out), 0u) << "gvgmap-build wrote nothing in 60 s";
	ASSERT_EQ(::kill(pid, SIGINT), 0);
	const int status = waitFor(pid, std::chrono::seconds(120));
	ASSERT_NE(status, -1) << "gvgmap-build did not stop within 120 s";
	const std::string err = readText(errFile);
	ASSERT_TRUE(WIFEXITED(status))
	    << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0)
	    << ": " << err;
	EXPECT_EQ(WEXITSTATUS(status), 2) << err;

	const auto lines = splitLines(err);
	ASSERT_EQ(lines.size(), 1u) << err;
	EXPECT_EQ(lines[0].rfind("gvgmap-build: " + input + ": interrupted", 0), 0u)
	    << lines[0];

	const std::string report = readText(out + "/report.json");
	ASSERT_TRUE(jsonLooksComplete(report)) << report;
	EXPECT_EQ(jsonBool(report, "partial"), true);
	const auto error = jsonString(report, "error");
	ASSERT_TRUE(error);
	EXPECT_TRUE(contains(*error, "interrupted")) << *error;
	EXPECT_TRUE(contains(*error, input)) << *error;
	const auto objects = jsonNumber(report, "objects");
	ASSERT_TRUE(objects);
	EXPECT_TRUE(contains(
	    *error, "after " + std::to_string(size_t(*objects)) + " objects"))
	    << *error;
	EXPECT_GT(*jsonNumber(report, "scans"), 0.0)
	    << "nothing read before the interrupt?";
	EXPECT_EQ(jsonString(report, "format"), std::string("carmen"));

	for (const auto& name : outputNames())
		EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
	EXPECT_TRUE(tmpFilesIn(out).empty());
	gvgmap::topo::CTopoMap map;
	ASSERT_NO_THROW(map.loadFromFile(out + "/map.gvgmap"));
	EXPECT_EQ(double(map.nodes().size()), *jsonNumber(report, "nodes"));
	EXPECT_EQ(double(map.arcs().size()), *jsonNumber(report, "edges"));
}
