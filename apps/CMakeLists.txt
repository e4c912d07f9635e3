# One executable per apps/<name>.cpp; every app links the library and Boost.Program_options.
file(GLOB OCSLAM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(OCSLAM_APPS "" CACHE INTERNAL "")
foreach(src ${OCSLAM_APP_SOURCES})
  get_filename_component(app ${src} NAME_WE)
  add_executable(${app} ${src})
  target_link_libraries(${app} PRIVATE ocslam::ocslam Boost::program_options spdlog::spdlog
                        nlohmann_json::nlohmann_json Ceres::ceres)
  # Where --plot finds tools/plot_ocslam.py (app/plot.h; $OCSLAM_TOOLS_DIR overrides).
  target_compile_definitions(${app} PRIVATE OCSLAM_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND OCSLAM_APPS ${app})
endforeach()
set(OCSLAM_APPS ${OCSLAM_APPS} CACHE INTERNAL "")
