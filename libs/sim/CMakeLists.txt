# The simulator: worlds (YAML and occupancy grids), laser, odometry and
# pan-tilt camera sensors, exact ground-truth GVG, and the recorder behind
# gvgmap-sim (and later gvgmap-explore).
gvgmap_add_library(sim DEPS gvgmap-gvg gvgmap-topo gvgmap-obs mrpt::kinematics
  mrpt::containers mrpt::maps mrpt::obs mrpt::img mrpt::random Boost::boost
  opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
  nlohmann_json::nlohmann_json)
