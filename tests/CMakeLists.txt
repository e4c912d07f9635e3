# All GoogleTest suites (tests/*_test.cpp) build into one binary; ctest sees every test case.
include(GoogleTest)
file(GLOB OCSLAM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ocslam_tests ${OCSLAM_TEST_SOURCES})
target_link_libraries(ocslam_tests PRIVATE ocslam::ocslam GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json Ceres::ceres)
target_compile_definitions(ocslam_tests PRIVATE
  OCSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCSLAM_DATASETS_DEFAULT="${OCSLAM_DATASETS}"
  OCSLAM_BIN_DIR="${PROJECT_BINARY_DIR}/apps")
# The app-level tests run the executables, so build them first.
if(OCSLAM_APPS)
  add_dependencies(ocslam_tests ${OCSLAM_APPS})
endif()
gtest_discover_tests(ocslam_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
