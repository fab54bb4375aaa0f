#include <gvgmap/topo/detailSheet.h>

#include <mrpt/core/format.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace gvgmap::topo
{
namespace
{
constexpr int kCaptionPx = 24;
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kRed(0, 0, 220);

void caption(cv::Mat& tile, const std::string& text)
{
	cv::rectangle(tile, {0, 0, tile.cols, kCaptionPx}, kWhite, cv::FILLED);
	cv::putText(
	    tile, text, {5, kCaptionPx - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kBlack,
	    1, cv::LINE_AA);
}
}  // namespace

std::vector<TDetailTile> disagreementTiles(
    const std::vector<mrpt::math::TPoint2D>& detected,
    const std::vector<mrpt::math::TPoint2D>& reference,
    const std::vector<std::pair<int, int>>& matches)
{
	std::vector<bool> detectedMatched(detected.size()),
	    referenceMatched(reference.size());
	for (const auto& [a, b] : matches)
	{
		detectedMatched.at(a) = true;
		referenceMatched.at(b) = true;
	}
	const auto nearest = [](const mrpt::math::TPoint2D& p, const auto& pts)
	{
		double d = -1;
		for (const auto& q : pts)
			if (const double e = (q - p).norm(); d < 0 || e < d)
				d = e;
		return d;
	};
	const auto add = [&](auto& out, const mrpt::math::TPoint2D& p,
	                     const char* what, const char* other, double d)
	{
		std::string text = mrpt::format("%s (%.2f, %.2f)", what, p.x, p.y);
		if (d >= 0)
			text += mrpt::format(", %s %.1f m", other, d);
		out.push_back({p, text});
	};
	std::vector<TDetailTile> tiles;
	for (size_t i = 0; i < reference.size(); i++)
		if (!referenceMatched[i])
			add(tiles, reference[i], "missed", "map",
			    nearest(reference[i], detected));
	for (size_t i = 0; i < detected.size(); i++)
		if (!detectedMatched[i])
			add(tiles, detected[i], "false", "reference",
			    nearest(detected[i], reference));
	return tiles;
}

cv::Mat renderDetailSheet(
    const TMapRenderData& d, const std::vector<TDetailTile>& tiles,
    const TDetailSheetOptions& o)
{
	const int side = o.tile_px;
	if (tiles.empty())
	{
		cv::Mat none(side, side, CV_8UC3, kWhite);
		caption(none, "nothing to show");
		return none;
	}
	// The top view at 2 cm per pixel: a 6 m tile is then ~300 px without
	// scaling up, its labels and lines at their usual size.
	TPngOptions png;
	png.resolution = 2 * o.half_width_m / (o.tile_px - kCaptionPx);
	png.max_size_px = 10000;
	const cv::Mat map = renderMapImage(d, png);
	const TPngMapping m = computePngMapping(d, png);
	const int cols = std::min<int>(o.columns, static_cast<int>(tiles.size()));
	const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
	cv::Mat sheet(rows * side, cols * side, CV_8UC3, kWhite);
	const int half = static_cast<int>(std::lround(o.half_width_m * m.scale));
	for (size_t k = 0; k < tiles.size(); k++)
	{
		// The window round the point, white where it leaves the picture.
		const cv::Point c = m.toPixel(tiles[k].at);
		const cv::Rect window(c.x - half, c.y - half, 2 * half, 2 * half);
		cv::Mat crop(window.size(), CV_8UC3, kWhite);
		const cv::Rect inside = window & cv::Rect(0, 0, map.cols, map.rows);
		if (!inside.empty())
			map(inside).copyTo(crop(inside - window.tl()));
		cv::Mat tile;
		cv::resize(
		    crop, tile, {side, side - kCaptionPx}, 0, 0, cv::INTER_NEAREST);
		const cv::Point centre(tile.cols / 2, tile.rows / 2);
		cv::drawMarker(tile, centre, kRed, cv::MARKER_TILTED_CROSS, 18, 2);
		cv::Mat framed(side, side, CV_8UC3, kWhite);
		tile.copyTo(framed(cv::Rect(0, kCaptionPx, side, side - kCaptionPx)));
		caption(framed, tiles[k].caption);
		cv::rectangle(framed, {0, 0, side, side}, kBlack, 1);
		const int r = static_cast<int>(k) / cols,
		          q = static_cast<int>(k) % cols;
		framed.copyTo(sheet(cv::Rect(q * side, r * side, side, side)));
	}
	return sheet;
}

}  // namespace gvgmap::topo
