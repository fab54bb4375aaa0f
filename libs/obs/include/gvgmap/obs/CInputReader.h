/* gvgmap: streaming readers of recorded robot data (MRPT rawlogs and
 * CARMEN logs), used by the gvgmap-build app. A reader returns the file's
 * observations one at a time, in file order, with what the format knows
 * besides the sensor data (odometry increments, corrected "truth" poses) and
 * where each item came from, so that a writer can reproduce the layout.
 *
 * Errors follow one rule: a missing or unreadable file throws at open time;
 * damage found while reading (truncated or corrupt data, unknown classes)
 * stops the stream, sets partial() and a one-line error(), and the items
 * read before the damage stay valid. Recoverable oddities (a malformed text
 * line, a timestamp going backwards) are collected in warnings(). */
#pragma once

#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace gvgmap::obs
{
/** One observation read from an input file, with its context. */
struct TInputItem
{
	/** The observation (CObservation2DRangeScan, CObservationOdometry, an
	 * image, anything): never null in an item returned by next(). */
	mrpt::obs::CObservation::Ptr obs;

	/** Actions/sensory-frame layout: the pose increment of the
	 * CActionRobotMovement2D of the action collection before the frame,
	 * attached to the first observation of the frame only. When frames are
	 * empty, their increments are composed into the next one attached. */
	bool hasOdometryIncrement = false;
	mrpt::poses::CPose2D odometryIncrement;

	/** Absolute odometry given alongside the observation (CARMEN FLASER /
	 * RLASER: odom_x odom_y odom_theta). */
	bool hasOdometry = false;
	mrpt::math::TPose2D odometry;

	/** Ground-truth pose (CARMEN "corrected" logs: the x y theta of the
	 * laser line; ROBOTLASER1: the robot pose). */
	bool hasTruth = false;
	mrpt::math::TPose2D truth;

	/** Rawlogs: 0-based index of the top-level object in the file (the
	 * observation, or the sensory frame holding it). CARMEN: 0. */
	size_t objectIndex = 0;
	/** CARMEN: 1-based line number. Rawlogs: 0. */
	size_t lineNumber = 0;

	/** Actions/sensory-frame layout: the frame holding `obs` and the action
	 * collection read before it (null when there was none). Both null in the
	 * observations-only layout. A writer reproducing the layout writes
	 * `actions` and `sensoryFrame` when indexInFrame == 0 and skips the other
	 * observations of the same frame. */
	mrpt::obs::CSensoryFrame::Ptr sensoryFrame;
	mrpt::obs::CActionCollection::Ptr actions;
	/** Position of `obs` inside `sensoryFrame` (0 in the obs-only layout). */
	size_t indexInFrame = 0;
};

/** Streaming input: call next() until it returns false, then look at
 * partial() / error() / warnings(). */
class CInputReader
{
public:
	using Ptr = std::shared_ptr<CInputReader>;

	virtual ~CInputReader();
	CInputReader(const CInputReader&) = delete;
	CInputReader& operator=(const CInputReader&) = delete;

	/** Reads the next item. \return false at the end of the data, or when
	 * reading stopped on an error (then partial() is true). */
	virtual bool next(TInputItem& out) = 0;

	/** A short name of the format: "rawlog" or "carmen". */
	virtual std::string formatName() const = 0;

	/** Share of the file read so far, in [0, 1] (decompressed bytes of a
	 * gzipped file against the size its trailer records); -1 when unknown.
	 * For progress bars. */
	virtual double progress() const { return -1; }

	/** The path given to the constructor. */
	const std::string& path() const { return m_path; }
	/** True when reading stopped before the end of the file on an error. */
	bool partial() const { return m_partial; }
	/** One-line description of the error when partial(), else empty. */
	const std::string& error() const { return m_error; }
	/** Recoverable problems, one line each: "FILE:LINE: reason" (CARMEN) or
	 * "FILE: object #N: reason" (rawlogs). */
	const std::vector<std::string>& warnings() const { return m_warnings; }
	/** Number of warnings raised; only the first kMaxWarnings are kept. */
	size_t warningCount() const { return m_warningCount; }
	static constexpr size_t kMaxWarnings = 10000;
	/** Number of items returned by next() so far. */
	size_t itemsRead() const { return m_itemsRead; }

protected:
	explicit CInputReader(std::string path);

	/** Stops the stream: sets partial() and error() (first line only). */
	void setError(const std::string& oneLine);
	void addWarning(const std::string& oneLine);
	void countItem() { m_itemsRead++; }

private:
	std::string m_path;
	bool m_partial = false;
	std::string m_error;
	std::vector<std::string> m_warnings;
	size_t m_warningCount = 0;
	size_t m_itemsRead = 0;
};

/** Opens `path` with the reader its name and content call for: CARMEN for
 * "*.log" / "*.log.gz" or a text file whose first word is a CARMEN message
 * type or a '#' comment, an MRPT rawlog otherwise (".rawlog", gzipped or
 * not). Throws std::runtime_error("FILE: cannot open ...") when the file is
 * missing or unreadable. */
CInputReader::Ptr openInput(const std::string& path);

/** Odometry coordinates and increments beyond this are corrupt [m]: no
 * building is 100 km across, and MRPT grids would try to cover them. */
constexpr double kMaxOdometry_m = 1e5;

/** A pose a file can really hold: finite, within kMaxOdometry_m of 0. */
bool isPossiblePose(const mrpt::math::TPose2D& p);

/** Updates `odo`, the robot's odometry pose, with what `it` carries: an
 * action's increment (sensory-frame rawlogs), a CObservationOdometry
 * (observations rawlogs, CARMEN ODOM), or the odometry written in a CARMEN
 * laser line. Returns false, leaving `odo` as it was, when that pose or
 * increment is not finite or beyond kMaxOdometry_m (a corrupt file). */
bool accumulateOdometry(const TInputItem& it, mrpt::poses::CPose2D& odo);

/** First line of an exception text (MRPT exceptions carry a multi-line
 * call stack), without trailing blanks. */
std::string firstLine(const std::string& text);

}  // namespace gvgmap::obs
