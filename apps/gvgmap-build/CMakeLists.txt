add_executable(gvgmap-build gvgmap-build_main.cpp ../common/memoryLimit.cpp)
target_link_libraries(gvgmap-build PRIVATE gvgmap-mapping mrpt::tclap)
