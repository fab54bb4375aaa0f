# Hybrid metric-topological map container (our replacement for the broken
# mrpt::hmtslam) and its exporters (json, graph, 3Dscene, png).
gvgmap_add_library(topo DEPS gvgmap-gvg mrpt::serialization mrpt::io mrpt::opengl
  mrpt::maps opencv_core opencv_imgproc opencv_imgcodecs)
