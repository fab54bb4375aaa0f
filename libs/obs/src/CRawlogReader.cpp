#include <gvgmap/obs/CRawlogReader.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/img/CImage.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "gz_streams.h"

namespace gvgmap::obs
{
struct CRawlogReader::Impl
{
	explicit Impl(const std::string& path) : stream(path), archive(stream) {}

	detail::CCheckedGzStream stream;
	mrpt::serialization::CArchiveStreamBase<detail::CCheckedGzStream> archive;

	size_t objects = 0;  //!< top-level objects deserialized
	bool done = false;
	bool sawSF = false, sawObs = false;

	//! The actions read since the last sensory frame:
	mrpt::obs::CActionCollection::Ptr actions;
	//! Odometry increment not attached to an item yet:
	bool hasIncrement = false;
	mrpt::poses::CPose2D increment;

	//! The sensory frame whose observations are being returned:
	mrpt::obs::CSensoryFrame::Ptr frame;
	mrpt::obs::CActionCollection::Ptr frameActions;
	size_t frameObject = 0;  //!< its object index
	size_t frameNext = 0;    //!< next observation to return
};

CRawlogReader::CRawlogReader(const std::string& path)
    : CInputReader(path), m_impl(std::make_unique<Impl>(path))
{
	const std::string dir = imagesDirectoryFor(path);
	std::error_code ec;
	if (std::filesystem::is_directory(dir, ec))
	{
		m_imagesDir = dir;
		mrpt::img::CImage::setImagesPathBase(dir);
	}
}

CRawlogReader::~CRawlogReader() = default;

double CRawlogReader::progress() const
{
	return m_impl->stream.fraction();
}

size_t CRawlogReader::objectsRead() const
{
	return m_impl->objects;
}
bool CRawlogReader::sawSensoryFrameLayout() const
{
	return m_impl->sawSF;
}
bool CRawlogReader::sawObservationsLayout() const
{
	return m_impl->sawObs;
}

std::string CRawlogReader::imagesDirectoryFor(const std::string& rawlogPath)
{
	namespace fs = std::filesystem;
	const fs::path p(rawlogPath);
	fs::path name = p.filename();
	if (name.extension() == ".gz")
		name = name.stem();
	return (p.parent_path() / (name.stem().string() + "_Images")).string();
}

namespace
{
/** A one-line reason from an exception thrown while deserializing. MRPT
 * exceptions read "==== MRPT exception ====\nMessage:  ...\nLocation: ...
 * \nCall stack backtrace:..." and nest ("Exception while parsing typed
 * object 'X'...\nOriginal exception:\n==== MRPT exception ===="...): keep
 * the outermost message and, when nested, the innermost one (the cause). */
std::string reasonOf(const std::exception& e)
{
	// A corrupt size field makes MRPT allocate more than the memory budget
	// (apps/common/memoryLimit.h) allows.
	if (dynamic_cast<const std::bad_alloc*>(&e))
		return "out of memory while reading it (a corrupt size field?)";
	const std::string text = e.what();
	const std::string tag = "Message:";
	std::vector<std::string> messages;
	for (size_t p = text.find(tag); p != std::string::npos;
	     p = text.find(tag, p + tag.size()))
	{
		if (p > 0 && text[p - 1] != '\n')
			continue;
		std::string m = firstLine(text.substr(p + tag.size()));
		const size_t b = m.find_first_not_of(' ');
		messages.push_back(b == std::string::npos ? "" : m.substr(b));
	}
	if (messages.empty())
	{
		const std::string s = firstLine(text);
		return s.empty() ? std::string("unknown error") : s;
	}
	if (messages.size() == 1 || messages.back() == messages.front())
		return messages.front();
	return messages.front() + ": " + messages.back();
}
}  // namespace

bool CRawlogReader::next(TInputItem& out)
{
	auto& m = *m_impl;
	for (;;)
	{
		// Observations of the current sensory frame first:
		while (m.frame && m.frameNext < m.frame->size())
		{
			const size_t i = m.frameNext++;
			auto o = m.frame->getObservationByIndex(i);
			if (!o)
				continue;
			out = TInputItem();
			out.obs = o;
			out.objectIndex = m.frameObject;
			out.sensoryFrame = m.frame;
			out.actions = m.frameActions;
			out.indexInFrame = i;
			if (m.hasIncrement)
			{
				out.hasOdometryIncrement = true;
				out.odometryIncrement = m.increment;
				m.hasIncrement = false;
			}
			countItem();
			return true;
		}
		m.frame.reset();
		m.frameActions.reset();

		if (m.done)
			return false;

		const size_t index = m.objects;
		mrpt::serialization::CSerializable::Ptr obj;
		try
		{
			m.archive >> obj;
		}
		catch (const mrpt::serialization::CExceptionEOF&)
		{
			// The data ended between two objects: the end of the file, unless
			// the gzip stream was cut there.
			m.done = true;
			if (const auto why = m.stream.endOfDataError(); !why.empty())
				setError(
				    path() + ": object #" + std::to_string(index) + ": " + why);
			return false;
		}
		catch (const std::exception& e)
		{
			m.done = true;
			setError(
			    path() + ": object #" + std::to_string(index) + ": " +
			    reasonOf(e));
			return false;
		}
		m.objects++;
		if (!obj)
			continue;  // a stored nullptr

		if (auto ac =
		        std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj))
		{
			m.actions = ac;
			const auto mv = ac->getBestMovementEstimation();
			if (mv && mv->poseChange.get())
			{
				const auto inc = mv->poseChange->getMeanVal();
				// Empty frames: compose into the next attached increment.
				m.increment = m.hasIncrement ? m.increment + inc : inc;
				m.hasIncrement = true;
			}
			continue;
		}
		if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj))
		{
			m.sawSF = true;
			m.frame = sf;
			m.frameActions = m.actions;
			m.actions.reset();
			m.frameObject = index;
			m.frameNext = 0;
			continue;
		}
		if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservation>(obj))
		{
			m.sawObs = true;
			out = TInputItem();
			out.obs = o;
			out.objectIndex = index;
			countItem();
			return true;
		}
		addWarning(
		    path() + ": object #" + std::to_string(index) +
		    ": skipped top-level object of class " +
		    obj->GetRuntimeClass()->className);
	}
}

}  // namespace gvgmap::obs
