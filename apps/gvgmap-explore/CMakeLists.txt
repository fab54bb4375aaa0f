add_executable(gvgmap-explore gvgmap-explore_main.cpp)
target_link_libraries(gvgmap-explore PRIVATE gvgmap-sim mrpt::tclap)
