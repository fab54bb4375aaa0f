/* gvgmap: streaming reader of MRPT rawlogs, in both layouts (actions /
 * sensory frames, and observations only, possibly mixed), gzipped or not. */
#pragma once

#include <gvgmap/obs/CInputReader.h>

#include <memory>
#include <string>

namespace gvgmap::obs
{
/** Reads a rawlog one top-level object at a time and returns one item per
 * observation: each observation of a CSensoryFrame in turn (the odometry
 * increment of the preceding CActionCollection attached to the first one),
 * and each stand-alone CObservation as is. Other top-level objects are
 * skipped.
 *
 * The "<basename>_Images" folder beside the file (e.g. "a.rawlog" ->
 * "a_Images"), when it exists, is passed to
 * mrpt::img::CImage::setImagesPathBase() so externally stored images load.
 *
 * A truncated or corrupt file, or an object of an unregistered class, stops
 * the stream with partial() and error() = "FILE: object #N: reason", N being
 * the 0-based index of the object that failed.
 */
class CRawlogReader : public CInputReader
{
public:
	/** Opens the file; throws std::runtime_error("FILE: cannot open ...")
	 * when it is missing or unreadable. */
	explicit CRawlogReader(const std::string& path);
	~CRawlogReader() override;

	bool next(TInputItem& out) override;
	std::string formatName() const override { return "rawlog"; }
	double progress() const override;

	/** The external images folder set with CImage::setImagesPathBase(), or
	 * empty when "<basename>_Images" does not exist. */
	const std::string& imagesDirectory() const { return m_imagesDir; }
	/** Top-level objects deserialized so far (actions, frames, obs...). */
	size_t objectsRead() const;
	/** Layouts seen so far. */
	bool sawSensoryFrameLayout() const;
	bool sawObservationsLayout() const;

	/** "<dir>/<name without extension>_Images" for a rawlog path. */
	static std::string imagesDirectoryFor(const std::string& rawlogPath);

private:
	struct Impl;
	std::unique_ptr<Impl> m_impl;
	std::string m_imagesDir;
};

}  // namespace gvgmap::obs
