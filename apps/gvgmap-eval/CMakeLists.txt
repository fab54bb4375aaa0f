add_executable(gvgmap-eval gvgmap-eval_main.cpp ../common/memoryLimit.cpp)
target_link_libraries(gvgmap-eval PRIVATE gvgmap-mapping gvgmap-sim mrpt::tclap)
