# The ocslam library, one static library per folder of lib/ocslam (docs/architecture.md).
#
# Each layer declares the layers it may use. The layering is enforced by the build: a layer is
# compiled against an include tree (build/lib/layers/<layer>/ocslam/) that holds only its own
# folder and those of the layers it depends on (directly or through them), so an include of a
# header from a layer above, or from one it did not declare, fails with "No such file". The
# targets also link only what they declare, so a call upwards fails at link time.
#
# Apps, tests and installed users link the umbrella target ocslam::ocslam, which sees every
# public header under the one include root.

set(OCSLAM_LAYER_ROOT ${CMAKE_CURRENT_BINARY_DIR}/layers)
set(OCSLAM_LAYERS "")

# ocslam_layer(<folder> [DEPS <layer>...] [PUBLIC_LIBS <target>...] [PRIVATE_LIBS <target>...])
function(ocslam_layer name)
  cmake_parse_arguments(L "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  # The closure of the declared layers: this layer's own plus every layer below it.
  set(closure ${name})
  foreach(dep ${L_DEPS})
    if(NOT TARGET ocslam_${dep})
      message(FATAL_ERROR "layer '${name}' depends on '${dep}', which is not declared before it")
    endif()
    get_property(dep_closure GLOBAL PROPERTY OCSLAM_LAYER_CLOSURE_${dep})
    list(APPEND closure ${dep_closure})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set_property(GLOBAL PROPERTY OCSLAM_LAYER_CLOSURE_${name} ${closure})

  # The include tree this layer is compiled against.
  set(tree ${OCSLAM_LAYER_ROOT}/${name})
  file(REMOVE_RECURSE ${tree})
  file(MAKE_DIRECTORY ${tree}/ocslam)
  foreach(visible ${closure})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/ocslam/${visible} ${tree}/ocslam/${visible}
         SYMBOLIC)
  endforeach()

  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ocslam/${name}/*.cpp)
  add_library(ocslam_${name} STATIC ${sources})
  target_include_directories(ocslam_${name} PRIVATE ${tree})
  set(deps "")
  foreach(dep ${L_DEPS})
    list(APPEND deps ocslam_${dep})
  endforeach()
  target_link_libraries(ocslam_${name} PUBLIC ${deps} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
  set_target_properties(ocslam_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                  EXPORT_NAME ${name})
  set(OCSLAM_LAYERS ${OCSLAM_LAYERS} ocslam_${name} PARENT_SCOPE)
endfunction()

# Bottom to top. A layer may use only the layers named in its DEPS (and theirs).
ocslam_layer(core PUBLIC_LIBS Eigen3::Eigen)
ocslam_layer(models DEPS core)
ocslam_layer(io DEPS core models PUBLIC_LIBS nlohmann_json::nlohmann_json)
ocslam_layer(sim DEPS core models)
ocslam_layer(estimators DEPS core models)
ocslam_layer(association DEPS core estimators)
ocslam_layer(eval DEPS core estimators)
ocslam_layer(batch DEPS core models estimators PRIVATE_LIBS Ceres::ceres SuiteSparse::CCOLAMD SuiteSparse::SPQR SuiteSparse::CHOLMOD)
ocslam_layer(registry DEPS estimators batch)
ocslam_layer(replay DEPS core io estimators association eval batch registry
             PUBLIC_LIBS Threads::Threads nlohmann_json::nlohmann_json)
# Every file ocslam writes, and the readers of its own result files (docs/outputs.md).
ocslam_layer(output DEPS core io eval batch replay PUBLIC_LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(ocslam_output PRIVATE OCSLAM_VERSION="${PROJECT_VERSION}")
ocslam_layer(app DEPS core io sim estimators eval batch registry replay output PUBLIC_LIBS Boost::program_options
             PRIVATE_LIBS spdlog::spdlog)
# Where --plot finds tools/plot_ocslam.py (app/plot.h; $OCSLAM_TOOLS_DIR overrides).
target_compile_definitions(ocslam_app PRIVATE OCSLAM_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")

# The umbrella target: every layer and the whole include root.
add_library(ocslam INTERFACE)
add_library(ocslam::ocslam ALIAS ocslam)
target_include_directories(ocslam INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ocslam INTERFACE ${OCSLAM_LAYERS})

install(TARGETS ocslam ${OCSLAM_LAYERS} EXPORT ocslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Every public header; the two internal ones (they include Ceres, a private dependency, and say
# "Internal:") stay in the tree.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ocslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h"
  PATTERN "factors.h" EXCLUDE
  PATTERN "map_continuation.h" EXCLUDE)
