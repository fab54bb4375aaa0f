# Integration tests (apps on real data, bad input, plugin loading by stock
# MRPT tools). Unit tests live beside their sources in libs/*/src.
file(GLOB integration_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(integration_src)
  add_executable(test_integration ${integration_src})
  target_link_libraries(test_integration PRIVATE gvgmap-mapping gvgmap-sim GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_integration PRIVATE
    GVGMAP_SHARED_DIR="${GVGMAP_SHARED_DIR}"
    GVGMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GVGMAP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    GVGMAP_SENA_RAWLOG="${GVGMAP_SENA_RAWLOG}")
  # The tests run the apps: rebuild them with the libraries.
  add_dependencies(test_integration gvgmap-build gvgmap-eval gvgmap-sim-app gvgmap-explore)
  gtest_discover_tests(test_integration DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS integration)
endif()
