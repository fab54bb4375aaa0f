cmake_minimum_required(VERSION 3.16)
project(gvgmap VERSION 0.1.0 LANGUAGES CXX)

# gvgmap: qualitative GVG maps of indoor environments (Hayet et al., IROS 2002).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Shared libraries: MRPT_INITIALIZER class registration must not be dropped by
# the linker, and the plugin loaded by stock MRPT apps links them.
set(BUILD_SHARED_LIBS ON)

foreach(m system io serialization config containers math poses obs maps slam tclap
        graphs graphslam opengl img topography kinematics random)
  find_package(mrpt-${m} REQUIRED)
endforeach()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

include(cmake/gvgmap_add_library.cmake)
enable_testing()
include(GoogleTest)

# Where tests find ../shared (absent outside CI: those tests skip).
set(GVGMAP_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared data folder")
set(GVGMAP_SENA_RAWLOG
    "/usr/share/mrpt/datasets/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog"
    CACHE FILEPATH "MRPT sample corridor loop")

add_subdirectory(libs/laser)
add_subdirectory(libs/topo)
add_subdirectory(libs/gvg)
add_subdirectory(libs/obs)
add_subdirectory(libs/mapping)
add_subdirectory(libs/sim)
add_subdirectory(apps)
add_subdirectory(tests)
add_subdirectory(benchmarks)
