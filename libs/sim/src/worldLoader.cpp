#include <gvgmap/sim/worldLoader.h>
#include <mrpt/containers/yaml.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace gvgmap::sim
{
using mrpt::containers::yaml;
using mrpt::math::TPoint2D;

namespace
{
/** Reads YAML values, naming the file and the path in every error. */
struct TYamlReader
{
	std::string file;

	[[noreturn]] void fail(
	    const std::string& where, const std::string& what) const
	{
		throw std::runtime_error(file + ": " + where + ": " + what);
	}
	double number(const yaml& n, const std::string& where) const
	{
		if (!n.isScalar())
			fail(where, "expected a number");
		try
		{
			return n.as<double>();
		}
		catch (const std::exception&)
		{
			fail(where, "expected a number");
		}
	}
	double number(
	    const yaml& m, const std::string& key, const std::string& where,
	    double def) const
	{
		return m.has(key) ? number(m[key], where + "." + key) : def;
	}
	std::string text(
	    const yaml& m, const std::string& key, const std::string& where,
	    const std::string& def) const
	{
		if (!m.has(key))
			return def;
		if (!m[key].isScalar())
			fail(where + "." + key, "expected a string");
		return m[key].as<std::string>();
	}
	TPoint2D point(const yaml& n, const std::string& where) const
	{
		if (!n.isSequence() || n.size() != 2)
			fail(where, "expected [x, y]");
		return {number(n(0), where + "[0]"), number(n(1), where + "[1]")};
	}
	TPoint2D point(
	    const yaml& m, const std::string& key, const std::string& where) const
	{
		if (!m.has(key))
			fail(where, "missing '" + key + "'");
		return point(m[key], where + "." + key);
	}
	TSurfaceLook look(
	    const yaml& m, const std::string& key, const std::string& where,
	    const TSurfaceLook& def) const
	{
		if (!m.has(key))
			return def;
		const yaml& n = m[key];
		const std::string w = where + "." + key;
		if (!n.isMap())
			fail(w, "expected {texture, color, scale}");
		TSurfaceLook l = def;
		l.texture = text(n, "texture", w, def.texture);
		l.scale = number(n, "scale", w, def.scale);
		if (l.scale <= 0)
			fail(w + ".scale", "must be > 0");
		if (n.has("color"))
		{
			const yaml& c = n["color"];
			if (!c.isSequence() || c.size() != 3)
				fail(w + ".color", "expected [r, g, b] (0-255)");
			auto ch = [&](int i)
			{
				const double v = number(c(i), w + ".color");
				if (v < 0 || v > 255)
					fail(w + ".color", "values must be 0-255");
				return static_cast<uint8_t>(v);
			};
			l.color = mrpt::img::TColor(ch(0), ch(1), ch(2));
		}
		return l;
	}
	const yaml::sequence_t& list(const yaml& m, const std::string& key) const
	{
		static const yaml::sequence_t empty;
		if (!m.has(key) || m[key].isNullNode())
			return empty;
		if (!m[key].isSequence())
			fail(key, "expected a list");
		return m[key].asSequence();
	}
};

std::string at(const std::string& section, size_t i)
{
	return section + "[" + std::to_string(i) + "]";
}

/** Removes the part of every wall collinear with a-b and overlapping it
 * (doors and openings are cut out of the walls they sit on). */
void cutWalls(TWorld& w, const TPoint2D& a, const TPoint2D& b)
{
	const TPoint2D d = b - a;
	const double len = d.norm();
	if (len <= 0)
		return;
	const TPoint2D u = d * (1.0 / len);
	const double tol = 0.02;
	std::vector<TWallSegment> out;
	for (const auto& s : w.walls)
	{
		auto side = [&](const TPoint2D& p)
		{
			const TPoint2D q = p - a;
			return u.x * q.y - u.y * q.x;
		};
		if (std::abs(side(s.a)) > tol || std::abs(side(s.b)) > tol)
		{
			out.push_back(s);
			continue;
		}
		const double ta = (s.a - a).x * u.x + (s.a - a).y * u.y;
		const double tb = (s.b - a).x * u.x + (s.b - a).y * u.y;
		const double lo = std::min(ta, tb), hi = std::max(ta, tb);
		if (hi <= 0 || lo >= len)
		{
			out.push_back(s);
			continue;
		}
		auto pointAt = [&](double t) { return a + u * t; };
		if (lo < 0)
		{
			TWallSegment p = s;
			p.a = pointAt(lo);
			p.b = a;
			out.push_back(p);
		}
		if (hi > len)
		{
			TWallSegment p = s;
			p.a = b;
			p.b = pointAt(hi);
			out.push_back(p);
		}
	}
	w.walls = std::move(out);
}

void addPolygon(
    TWorld& w, const std::vector<TPoint2D>& pts, double height,
    const TSurfaceLook& look, const std::string& source)
{
	for (size_t i = 0; i < pts.size(); i++)
	{
		TWallSegment s;
		s.a = pts[i];
		s.b = pts[(i + 1) % pts.size()];
		s.height = height;
		s.look = look;
		s.source = source;
		w.walls.push_back(s);
	}
}

TLandmark readLandmark(
    const TYamlReader& r, const yaml& n, const std::string& where)
{
	if (!n.isMap())
		r.fail(where, "expected a map");
	TLandmark l;
	l.id = r.text(n, "id", where, "");
	if (l.id.empty())
		r.fail(where, "missing 'id'");
	try
	{
		l.type = landmarkTypeFromName(r.text(n, "type", where, "poster"));
	}
	catch (const std::invalid_argument& e)
	{
		r.fail(where + ".type", e.what());
	}
	l.base_left = r.point(n, "left", where);
	l.base_right = r.point(n, "right", where);
	if (l.width() < 0.01)
		r.fail(where, "left and right are the same point");
	const bool isDoor = l.type == TLandmarkType::Door;
	l.elevation = r.number(n, "elevation", where, isDoor ? 0.0 : 1.0);
	l.height = r.number(n, "height", where, isDoor ? 2.0 : 0.8);
	if (l.height <= 0)
		r.fail(where + ".height", "must be > 0");
	TSurfaceLook def;
	def.texture = landmarkTypeName(l.type);
	def.color = {255, 255, 255};
	l.look = r.look(n, "look", where, def);
	return l;
}

void readLighting(const TYamlReader& r, const yaml& root, TLighting& L)
{
	if (!root.has("lighting"))
		return;
	const yaml& n = root["lighting"];
	if (!n.isMap())
		r.fail("lighting", "expected a map");
	L.gain = r.number(n, "gain", "lighting", L.gain);
	L.offset = r.number(n, "offset", "lighting", L.offset);
	L.gradient = r.number(n, "gradient", "lighting", L.gradient);
	L.frame_gain_std =
	    r.number(n, "frame_gain_std", "lighting", L.frame_gain_std);
	L.frame_offset_std =
	    r.number(n, "frame_offset_std", "lighting", L.frame_offset_std);
	if (n.has("gradient_direction"))
	{
		TPoint2D d =
		    r.point(n["gradient_direction"], "lighting.gradient_direction");
		if (d.norm() <= 0)
			r.fail("lighting.gradient_direction", "zero vector");
		L.gradient_direction = d * (1.0 / d.norm());
	}
}

yaml parseYamlFile(const std::string& file)
{
	if (!mrpt::system::fileExists(file))
		throw std::runtime_error(file + ": cannot open file");
	try
	{
		return yaml::FromFile(file);
	}
	catch (const std::exception& e)
	{
		std::string msg = e.what();
		std::replace(msg.begin(), msg.end(), '\n', ' ');
		throw std::runtime_error(file + ": not valid YAML: " + msg);
	}
}

std::string lowerExtension(const std::string& file)
{
	std::string f = file;
	std::transform(f.begin(), f.end(), f.begin(), ::tolower);
	if (f.size() > 3 && f.substr(f.size() - 3) == ".gz")
		return mrpt::system::extractFileExtension(f.substr(0, f.size() - 3)) +
		       ".gz";
	return mrpt::system::extractFileExtension(f);
}

TWorld gridToWorld(
    const mrpt::maps::COccupancyGridMap2D& g, double freeThreshold,
    const TWorldLoadOptions& opts)
{
	const int W = static_cast<int>(g.getSizeX()),
	          H = static_cast<int>(g.getSizeY());
	cv::Mat obstacle(H, W, CV_8UC1);
	for (int cy = 0; cy < H; cy++)
		for (int cx = 0; cx < W; cx++)
			obstacle.at<uint8_t>(H - 1 - cy, cx) =
			    g.getCell(cx, cy) > freeThreshold ? 0 : 255;
	return worldFromObstacleMask(
	    obstacle, g.getResolution(), {g.getXMin(), g.getYMin()}, opts);
}
}  // namespace

TWorld loadYamlWorld(const std::string& file)
{
	const TYamlReader r{file};
	const yaml root = parseYamlFile(file);
	if (!root.isMap())
		r.fail("top level", "expected a map");
	TWorld w;
	w.source_file = file;
	w.name = r.text(root, "name", "", mrpt::system::extractFileName(file));
	w.ceiling_height = r.number(root, "ceiling_height", "", w.ceiling_height);
	const double wallHeight = r.number(root, "wall_height", "", 2.5);
	const TSurfaceLook wallLook =
	    r.look(root, "wall_look", "", {"concrete", {205, 200, 190}, 1.0});
	w.floor = r.look(root, "floor", "", w.floor);
	w.ceiling = r.look(root, "ceiling", "", w.ceiling);
	readLighting(r, root, w.lighting);
	if (root.has("free_point"))
		w.free_point = r.point(root["free_point"], "free_point");

	const auto& walls = r.list(root, "walls");
	for (size_t i = 0; i < walls.size(); i++)
	{
		const std::string where = at("walls", i);
		const yaml& n = walls[i];
		if (!n.isMap() || !n.has("points"))
			r.fail(where, "expected {points: [[x, y], ...]}");
		const yaml& p = n["points"];
		if (!p.isSequence() || p.size() < 2)
			r.fail(where + ".points", "needs at least 2 points");
		std::vector<TPoint2D> pts;
		for (size_t k = 0; k < p.size(); k++)
			pts.push_back(r.point(p(k), at(where + ".points", k)));
		const bool closed = n.has("closed") && n["closed"].as<bool>();
		const double h = r.number(n, "height", where, wallHeight);
		const TSurfaceLook look = r.look(n, "look", where, wallLook);
		for (size_t k = 0; k + 1 < pts.size() + (closed ? 1 : 0); k++)
		{
			TWallSegment s;
			s.a = pts[k];
			s.b = pts[(k + 1) % pts.size()];
			if ((s.b - s.a).norm() < 1e-6)
				continue;
			s.height = h;
			s.look = look;
			s.source = where;
			w.walls.push_back(s);
		}
	}

	const auto& openings = r.list(root, "openings");
	for (size_t i = 0; i < openings.size(); i++)
	{
		const std::string where = at("openings", i);
		cutWalls(
		    w, r.point(openings[i], "a", where),
		    r.point(openings[i], "b", where));
	}

	const auto& doors = r.list(root, "doors");
	for (size_t i = 0; i < doors.size(); i++)
	{
		const std::string where = at("doors", i);
		const yaml& n = doors[i];
		const TPoint2D a = r.point(n, "a", where), b = r.point(n, "b", where);
		const std::string id =
		    r.text(n, "id", where, "door_" + std::to_string(i));
		const std::string state = r.text(n, "state", where, "closed");
		if (state != "open" && state != "closed")
			r.fail(where + ".state", "must be open or closed");
		const double h = r.number(n, "height", where, 2.05);
		TSurfaceLook leafLook;
		leafLook.texture = "door";
		leafLook.color = {190, 150, 110};
		leafLook = r.look(n, "look", where, leafLook);
		cutWalls(w, a, b);
		// The leaf: in the opening when closed, swung about the hinge `a`
		// by open_angle_deg (counter-clockwise, default 90) when open.
		TPoint2D leafEnd = b;
		if (state == "open")
		{
			const double ang =
			    mrpt::DEG2RAD(r.number(n, "open_angle_deg", where, 90.0));
			const TPoint2D d = b - a;
			leafEnd = {
			    a.x + d.x * std::cos(ang) - d.y * std::sin(ang),
			    a.y + d.x * std::sin(ang) + d.y * std::cos(ang)};
		}
		TWallSegment leaf;
		leaf.a = a;
		leaf.b = leafEnd;
		leaf.height = h;
		leaf.look = leafLook;
		leaf.source = where;
		w.walls.push_back(leaf);
		// The door is a landmark on both faces of its leaf.
		for (int side = 0; side < 2; side++)
		{
			TLandmark l;
			l.id = id + (side == 0 ? "_front" : "_back");
			l.type = TLandmarkType::Door;
			l.base_left = side == 0 ? a : leafEnd;
			l.base_right = side == 0 ? leafEnd : a;
			l.elevation = 0;
			l.height = h;
			l.look = leafLook;
			w.landmarks.push_back(l);
		}
	}

	const auto& obstacles = r.list(root, "obstacles");
	for (size_t i = 0; i < obstacles.size(); i++)
	{
		const std::string where = at("obstacles", i);
		const yaml& n = obstacles[i];
		const std::string type = r.text(n, "type", where, "box");
		const TPoint2D c = r.point(n, "center", where);
		const double h = r.number(n, "height", where, 1.0);
		const TSurfaceLook look =
		    r.look(n, "look", where, {"wood", {150, 110, 80}, 0.5});
		std::vector<TPoint2D> pts;
		if (type == "box")
		{
			const TPoint2D size = r.point(n, "size", where);
			if (size.x <= 0 || size.y <= 0)
				r.fail(where + ".size", "must be > 0");
			const double yaw =
			    mrpt::DEG2RAD(r.number(n, "yaw_deg", where, 0.0));
			const double cs = std::cos(yaw), sn = std::sin(yaw);
			for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
			{
				const double x = sx * size.x / 2, y = sy * size.y / 2;
				pts.push_back({c.x + cs * x - sn * y, c.y + sn * x + cs * y});
			}
		}
		else if (type == "column")
		{
			const double rad = r.number(n, "radius", where, 0.2);
			const int sides = static_cast<int>(r.number(n, "sides", where, 12));
			if (rad <= 0 || sides < 3)
				r.fail(where, "radius > 0 and sides >= 3");
			for (int k = 0; k < sides; k++)
			{
				const double t = 2 * M_PI * k / sides;
				pts.push_back(
				    {c.x + rad * std::cos(t), c.y + rad * std::sin(t)});
			}
		}
		else
			r.fail(where + ".type", "must be box or column");
		addPolygon(w, pts, h, look, where);
	}

	const auto& landmarks = r.list(root, "landmarks");
	for (size_t i = 0; i < landmarks.size(); i++)
		w.landmarks.push_back(
		    readLandmark(r, landmarks[i], at("landmarks", i)));

	if (w.walls.empty())
		r.fail("walls", "the world has no walls");
	w.updateBounds();
	return w;
}

void addYamlLandmarks(TWorld& w, const std::string& file)
{
	const TYamlReader r{file};
	const yaml root = parseYamlFile(file);
	if (!root.isMap())
		r.fail("top level", "expected a map");
	readLighting(r, root, w.lighting);
	const auto& landmarks = r.list(root, "landmarks");
	for (size_t i = 0; i < landmarks.size(); i++)
		w.landmarks.push_back(
		    readLandmark(r, landmarks[i], at("landmarks", i)));
}

TWorld worldFromObstacleMask(
    const cv::Mat& obstacle, double res, const TPoint2D& origin,
    const TWorldLoadOptions& opts)
{
	TWorld w;
	const int H = obstacle.rows, W = obstacle.cols;
	auto occ = [&](int r, int c)
	{
		// Outside the image counts as obstacle: the world is closed.
		if (r < 0 || c < 0 || r >= H || c >= W)
			return true;
		return obstacle.at<uint8_t>(r, c) != 0;
	};
	// World coordinates of the pixel corner (row r, col c) = its top-left.
	auto corner = [&](int r, int c)
	{ return TPoint2D(origin.x + c * res, origin.y + (H - r) * res); };
	auto add = [&](const TPoint2D& a, const TPoint2D& b)
	{
		TWallSegment s;
		s.a = a;
		s.b = b;
		s.height = opts.grid_wall_height;
		s.look = opts.grid_wall_look;
		s.source = "grid";
		w.walls.push_back(s);
	};
	// Horizontal boundaries: between rows r-1 and r, runs along c, split
	// where the boundary changes side (so runs only touch at end points).
	for (int r = 0; r <= H; r++)
	{
		int start = -1, kind = 0;
		for (int c = 0; c <= W; c++)
		{
			int k = 0;
			if (c < W)
			{
				const bool up = occ(r - 1, c), down = occ(r, c);
				if (up != down)
					k = up ? 1 : 2;
				// Only boundaries touching a free cell inside the image.
				if (k && ((k == 1 && r >= H) || (k == 2 && r <= 0)))
					k = 0;
			}
			if (k != kind)
			{
				if (kind)
					add(corner(r, start), corner(r, c));
				start = c;
				kind = k;
			}
		}
	}
	for (int c = 0; c <= W; c++)
	{
		int start = -1, kind = 0;
		for (int r = 0; r <= H; r++)
		{
			int k = 0;
			if (r < H)
			{
				const bool left = occ(r, c - 1), right = occ(r, c);
				if (left != right)
					k = left ? 1 : 2;
				if (k && ((k == 1 && c >= W) || (k == 2 && c <= 0)))
					k = 0;
			}
			if (k != kind)
			{
				if (kind)
					add(corner(start, c), corner(r, c));
				start = r;
				kind = k;
			}
		}
	}
	w.updateBounds();
	return w;
}

TWorld loadWorld(const std::string& file, const TWorldLoadOptions& opts)
{
	const std::string ext = lowerExtension(file);
	if (!mrpt::system::fileExists(file))
		throw std::runtime_error(file + ": cannot open file");
	TWorld w;
	if (ext == "yaml" || ext == "yml")
	{
		const yaml root = parseYamlFile(file);
		if (root.isMap() && root.has("image"))
		{
			mrpt::maps::COccupancyGridMap2D g;
			bool ok = false;
			try
			{
				ok = g.loadFromROSMapServerYAML(file);
			}
			catch (const std::exception&)
			{
			}
			if (!ok)
				throw std::runtime_error(
				    file + ": cannot load this ROS map_server YAML");
			const double freeThresh = root.has("free_thresh")
			                              ? root["free_thresh"].as<double>()
			                              : 0.196;
			w = gridToWorld(g, 1.0 - freeThresh, opts);
		}
		else
			w = loadYamlWorld(file);
	}
	else if (ext == "png" || ext == "pgm")
	{
		if (!(opts.resolution > 0))
			throw std::runtime_error(
			    file + ": image worlds need --resolution (m/pixel)");
		const cv::Mat img = cv::imread(file, cv::IMREAD_GRAYSCALE);
		if (img.empty())
			throw std::runtime_error(file + ": cannot read the image");
		cv::Mat obstacle = img <= 250;
		w = worldFromObstacleMask(obstacle, opts.resolution, {0, 0}, opts);
	}
	else if (ext == "gridmap" || ext == "gridmap.gz")
	{
		mrpt::maps::COccupancyGridMap2D g;
		try
		{
			mrpt::io::CFileGZInputStream f(file);
			auto arch = mrpt::serialization::archiveFrom(f);
			arch >> g;
		}
		catch (const std::exception&)
		{
			throw std::runtime_error(
			    file + ": not an MRPT COccupancyGridMap2D file");
		}
		w = gridToWorld(g, 0.65, opts);
	}
	else
		throw std::runtime_error(
		    file + ": unknown world format (.yaml, .png, .pgm, .gridmap[.gz])");
	if (w.walls.empty())
		throw std::runtime_error(file + ": the world has no walls");
	w.source_file = file;
	if (w.name.empty())
		w.name = mrpt::system::extractFileName(file);
	if (!opts.landmarks_file.empty())
		addYamlLandmarks(w, opts.landmarks_file);
	return w;
}

}  // namespace gvgmap::sim
