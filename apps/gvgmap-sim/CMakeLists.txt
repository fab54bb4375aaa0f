# The library target is gvgmap-sim (libs/sim): the app target has another
# name but the binary is bin/gvgmap-sim.
add_executable(gvgmap-sim-app gvgmap-sim_main.cpp)
set_target_properties(gvgmap-sim-app PROPERTIES OUTPUT_NAME gvgmap-sim)
target_link_libraries(gvgmap-sim-app PRIVATE gvgmap-sim mrpt::tclap)
