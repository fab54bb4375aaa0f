# Laser front-end: scan filtering, segmentation, wall tracking, events,
# meet-point hypotheses (paper section 2, figure 1), keyframe heading
# correction from wall directions.
gvgmap_add_library(laser DEPS mrpt::obs mrpt::maps mrpt::poses mrpt::math
  mrpt::config)
