/* gvgmap: the warnings of one gvgmap-build run. A log can repeat one
 * problem thousands of times (the CARMEN "corrected" logs of Radish hold an
 * ODOM line with timestamp 0 after every scan: 4791 "goes backwards" in
 * Freiburg 079), which would bury the one warning that matters. Each is
 * counted; of each kind (its text with every number blanked: the same
 * message at another line or object) the first kMaxPerKind are kept, then
 * one line says how many more there were. */
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gvgmap::mapping
{
class TWarningLog
{
public:
	static constexpr size_t kMaxPerKind = 5;
	static constexpr size_t kMaxLines = 1000;     //!< warnings kept
	static constexpr size_t kMaxSummaries = 100;  //!< "N more" lines

	void add(const std::string& warning);
	/** Every warning added, kept or not. */
	size_t count() const { return m_count; }
	/** The warnings kept, in order, then one line per kind with more than
	 * kMaxPerKind (the first kMaxSummaries such kinds): "N more warnings
	 * like: <the first of them>". */
	std::vector<std::string> lines() const;

	/** `text` with every run of digits (and decimal point between digits)
	 * replaced by '#'. */
	static std::string kindOf(const std::string& text);

private:
	struct TKind
	{
		size_t seen = 0;
		std::string first;
	};
	size_t m_count = 0;
	std::vector<std::string> m_kept;
	std::map<std::string, TKind> m_kinds;
	std::vector<std::string> m_kindOrder;  // kinds in order of first sight
};

}  // namespace gvgmap::mapping
