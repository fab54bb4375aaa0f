# The GVG: local segment Voronoi, incremental builder, layout optimisation,
# and the grid-based Voronoi baseline used for evaluation and benchmarks.
gvgmap_add_library(gvg DEPS gvgmap-laser mrpt::graphslam mrpt::maps mrpt::slam
  Boost::boost opencv_core opencv_imgproc)
