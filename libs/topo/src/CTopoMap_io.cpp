/* CTopoMap file I/O: gz-compressed CArchive, written atomically. */
#include <gvgmap/topo/CTopoMap.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>
#include <stdexcept>

#include "internal.h"

namespace gvgmap::topo
{
void CTopoMap::saveToFile(const std::string& path) const
{
	const std::string tmp = path + ".tmp";
	try
	{
		{
			mrpt::io::CFileGZOutputStream f;
			std::string err;
			if (!f.open(tmp, 1, err))
				throw std::runtime_error("cannot open " + tmp + ": " + err);
			auto ar = mrpt::serialization::archiveFrom(f);
			ar << *this;
			f.close();
		}
		std::filesystem::rename(tmp, path);
	}
	catch (const std::exception& e)
	{
		std::error_code ec;
		std::filesystem::remove(tmp, ec);
		throw std::runtime_error(
		    "Cannot save map file '" + path +
		    "': " + internal::oneLine(e.what()));
	}
}

void CTopoMap::loadFromFile(const std::string& path)
{
	CTopoMap loaded;
	try
	{
		if (!std::filesystem::is_regular_file(path))
			throw std::runtime_error("no such file");
		mrpt::io::CFileGZInputStream f;
		std::string err;
		if (!f.open(path, err))
			throw std::runtime_error("cannot open: " + err);
		auto ar = mrpt::serialization::archiveFrom(f);
		ar >> loaded;
	}
	catch (const std::exception& e)
	{
		throw std::runtime_error(
		    "Cannot load map file '" + path +
		    "': " + internal::oneLine(e.what()));
	}
	*this = std::move(loaded);
}

}  // namespace gvgmap::topo
