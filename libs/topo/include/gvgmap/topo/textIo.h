/* gvgmap: small text-output helpers shared by every writer of the project
 * (map.json, report.json, map.graph): atomic writes and JSON scalars. */
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace gvgmap::topo
{
/** Runs `fill` on a stream to path+".tmp", then renames it onto path, so an
 * interrupted run never leaves a half-written file.
 * \exception std::runtime_error naming `path`; the tmp file is removed. */
void writeTextFileAtomically(
    const std::string& path, const std::function<void(std::ostream&)>& fill);

/** The gist of a (possibly multi-line, MRPT-stacked) exception message. */
std::string oneLine(const std::string& what);

/** Shortest text reading back to the same double; "null" when not finite. */
std::string jsonNumber(double v);
/** A JSON string literal (quoted, escaped; invalid UTF-8 bytes become
 * \u00XX so the document stays valid). */
std::string jsonQuote(const std::string& s);
/** One line safe for a terminal: control and invalid UTF-8 bytes as \xNN. */
std::string printable(const std::string& s);

}  // namespace gvgmap::topo
