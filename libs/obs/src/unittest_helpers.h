/* gvgmap: helpers shared by the gvgmap::obs unit tests (not part of the
 * library: only *_unittest.cpp files include it). */
#pragma once

#include <gtest/gtest.h>
#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/laser/types.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace gvgmap::obs::test
{
/** Features with every field set to a distinct, non-default value. */
inline gvgmap::laser::TScanFeatures sampleFeatures()
{
	using namespace gvgmap::laser;
	TScanFeatures f;
	TLineSegment s;
	s.p0 = {1.5, -1.25};
	s.p1 = {4.75, -1.0};
	s.theta = -1.493;
	s.rho = 1.375;
	s.cov(0, 0) = 1e-4;
	s.cov(0, 1) = s.cov(1, 0) = -2e-5;
	s.cov(1, 1) = 3e-4;
	s.rmse = 0.0125;
	s.firstPoint = 3;
	s.lastPoint = 41;
	s.end0 = TEndpointType::Real;
	s.end1 = TEndpointType::Occluded;
	f.segments.push_back(s);
	s.p0 = {4.0, 1.25};
	s.p1 = {0.5, 1.0};
	s.theta = 1.6;
	s.rho = 1.1;
	s.cov(0, 1) = s.cov(1, 0) = 5e-6;
	s.rmse = 0.02;
	s.firstPoint = 90;
	s.lastPoint = 170;
	s.end0 = TEndpointType::Open;
	s.end1 = TEndpointType::Real;
	f.segments.push_back(s);

	f.corridor.valid = true;
	f.corridor.width = 2.375;
	f.corridor.offset = -0.125;
	f.corridor.heading = 0.0625;
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			f.corridor.cov(r, c) = (r == c ? 1e-3 : 1e-5) * (1 + r + 2 * c);
	f.corridor.wall1 = 1;
	f.corridor.wall2 = 0;
	f.corridor.scansTracked = 17;

	TWallEvent e;
	e.kind = TWallEventKind::Discontinuity;
	e.side = 1;
	e.position = {4.0, 1.25};
	e.resume = {5.5, 1.2};
	e.gap = 1.5;
	e.along = 4.0;
	f.events.push_back(e);
	e.kind = TWallEventKind::End;
	e.side = -1;
	e.position = {4.75, -1.0};
	e.resume = {0, 0};
	e.gap = 0;
	e.along = 4.75;
	f.events.push_back(e);

	TMeetPointHypothesis h;
	h.type = TMeetPointType::TJunctionRight;
	h.position = {5.5, 0.0625};
	h.distance = 5.5;
	h.confidence = 0.75;
	f.hypotheses.push_back(h);
	h.type = TMeetPointType::Crossing;
	h.position = {5.25, 0.0};
	h.distance = 5.25;
	h.confidence = 0.25;
	f.hypotheses.push_back(h);
	return f;
}

inline gvgmap::gvg::TMeetPoint sampleMeetPoint()
{
	gvgmap::gvg::TMeetPoint m;
	m.id = 42;
	m.type = gvgmap::laser::TMeetPointType::TJunctionLeft;
	m.degree = 3;
	m.pose = {12.5, -3.25, 1.5};
	m.mapPose = {12.25, -3.0, 1.4375};
	m.clearance = 1.125;
	m.exits = {{0.0, true, 7}, {1.5, false, -1}, {-3.0, true, 8}};
	m.observations = 23;
	m.visits = 2;
	m.firstSeen = 1137834230.5;
	m.truthPose = {12.0, -3.5, 1.25};
	m.hasTruth = true;
	return m;
}

/** A fresh, empty directory under the system temp dir, removed with the
 * object. */
class TempDir
{
public:
	explicit TempDir(const std::string& tag)
	{
		m_path = std::filesystem::temp_directory_path() /
		         ("gvgmap-obs-" + tag + "-" + std::to_string(::getpid()));
		std::filesystem::remove_all(m_path);
		std::filesystem::create_directories(m_path);
	}
	~TempDir()
	{
		std::error_code ec;
		std::filesystem::remove_all(m_path, ec);
	}
	std::string file(const std::string& name) const
	{
		return (m_path / name).string();
	}
	const std::filesystem::path& path() const { return m_path; }

private:
	std::filesystem::path m_path;
};

inline std::string senaRawlog()
{
	return "/usr/share/mrpt/datasets/"
	       "2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";
}

inline std::string sharedFile(const std::string& rel)
{
	return std::string(GVGMAP_SHARED_DIR) + "/" + rel;
}

}  // namespace gvgmap::obs::test
