# The ocslam library: every .cpp under lib/ocslam belongs to it.
file(GLOB_RECURSE OCSLAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ocslam/*.cpp)
add_library(ocslam ${OCSLAM_SOURCES})
add_library(ocslam::ocslam ALIAS ocslam)
target_include_directories(ocslam PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ocslam PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
                      PRIVATE Ceres::ceres)
set_target_properties(ocslam PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS ocslam EXPORT ocslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ocslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
