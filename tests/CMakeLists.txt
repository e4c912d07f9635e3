# The GoogleTest suites live in tests/<layer>/, one folder per layer of lib/ocslam (the layer of
# the code they test), and the tier of each file is in its name (tests/README.md):
#   <topic>_test.cpp unit, <topic>_app_test.cpp app, <topic>_dataset_test.cpp dataset,
#   <topic>_app_dataset_test.cpp app and dataset, <topic>_soak_test.cpp soak.
# Each layer and tier builds one executable, ocslam_<layer>[_<tier>]_tests, that links its
# layer's library and the layers its files include (never the umbrella), so an edit of a layer
# relinks only the test executables of that layer and of those that use it. ctest sees every
# test case with the labels of its file's tier; tests/check_tiers.py checks that each case's
# needs fit its file's tier.
include(GoogleTest)
set(OCSLAM_TEST_LAYERS core models io sim estimators association eval batch registry replay
                       output app)
# Tier -> file-name ending and ctest labels.
set(OCSLAM_TEST_TIERS unit app dataset app_dataset soak)
set(OCSLAM_TIER_ENDING_unit "_test.cpp")
set(OCSLAM_TIER_ENDING_app "_app_test.cpp")
set(OCSLAM_TIER_ENDING_dataset "_dataset_test.cpp")
set(OCSLAM_TIER_ENDING_app_dataset "_app_dataset_test.cpp")
set(OCSLAM_TIER_ENDING_soak "_soak_test.cpp")
set(OCSLAM_TIER_LABELS_unit unit)
set(OCSLAM_TIER_LABELS_app app)
set(OCSLAM_TIER_LABELS_dataset dataset)
set(OCSLAM_TIER_LABELS_app_dataset app dataset)
set(OCSLAM_TIER_LABELS_soak soak)

# The tier a test file's name declares.
function(ocslam_test_tier file out)
  get_filename_component(name ${file} NAME)
  foreach(tier app_dataset app dataset soak)  # the longest endings first
    string(LENGTH "${OCSLAM_TIER_ENDING_${tier}}" n)
    string(LENGTH "${name}" len)
    math(EXPR at "${len} - ${n}")
    if(at GREATER 0)
      string(SUBSTRING "${name}" ${at} -1 ending)
      if(ending STREQUAL OCSLAM_TIER_ENDING_${tier})
        set(${out} ${tier} PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
  set(${out} unit PARENT_SCOPE)
endfunction()

# The layer libraries and third-party targets the given test sources include, directly or
# through the headers of the project they include ("x.h" next to the file, in tests/ or at the
# top of the source tree).
function(ocslam_test_links out)
  set(links "")
  set(queue ${ARGN})
  set(seen "")
  while(queue)
    list(POP_FRONT queue file)
    if(file IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${file})
    get_filename_component(dir ${file} DIRECTORY)
    file(STRINGS ${file} lines REGEX "^#include [<\"]")
    foreach(line ${lines})
      if(line MATCHES "^#include [<\"]ocslam/([a-z_]+)/")
        list(APPEND links ocslam_${CMAKE_MATCH_1})
      elseif(line MATCHES "^#include <ceres/")
        list(APPEND links Ceres::ceres)
      elseif(line MATCHES "^#include \"([^\"]+)\"")
        foreach(base ${dir} ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
          if(EXISTS ${base}/${CMAKE_MATCH_1})
            get_filename_component(header ${base}/${CMAKE_MATCH_1} ABSOLUTE)
            list(APPEND queue ${header})
            break()
          endif()
        endforeach()
      endif()
    endforeach()
  endwhile()
  list(REMOVE_DUPLICATES links)
  set(${out} ${links} PARENT_SCOPE)
endfunction()

# Sets of test cases whose second label is set after discovery (see below).
set(OCSLAM_TWO_LABEL_LISTS "")

# ocslam_test_executable(<target> <tier> <sources>...)
function(ocslam_test_executable target tier)
  add_executable(${target} ${ARGN})
  ocslam_test_links(links ${ARGN})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/lib
                                               ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${links} GTest::gtest GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    OCSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OCSLAM_DATASETS_DEFAULT="${OCSLAM_DATASETS}"
    OCSLAM_BIN_DIR="${PROJECT_BINARY_DIR}/apps"
    OCSLAM_BUILD_DIR="${PROJECT_BINARY_DIR}")
  # The app-level tests run the executables, so build them first.
  if(tier MATCHES "^app" AND OCSLAM_APPS)
    add_dependencies(${target} ${OCSLAM_APPS})
  endif()
  set(OCSLAM_TEST_TARGETS ${OCSLAM_TEST_TARGETS} ${target} PARENT_SCOPE)
  list(GET OCSLAM_TIER_LABELS_${tier} 0 label)
  gtest_discover_tests(${target} TEST_LIST ${target}_cases DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${label} TIMEOUT 600)
  list(LENGTH OCSLAM_TIER_LABELS_${tier} labels)
  if(labels GREATER 1)
    set(OCSLAM_TWO_LABEL_LISTS ${OCSLAM_TWO_LABEL_LISTS} ${target}_cases PARENT_SCOPE)
  endif()
endfunction()

# Every *_test.cpp must be in a layer folder (a file anywhere else fails the configure).
file(GLOB_RECURSE OCSLAM_ALL_TEST_SOURCES CONFIGURE_DEPENDS
     LIST_DIRECTORIES false RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *_test.cpp)
set(OCSLAM_TEST_TARGETS "")
foreach(file ${OCSLAM_ALL_TEST_SOURCES})
  get_filename_component(dir ${file} DIRECTORY)
  if(NOT dir IN_LIST OCSLAM_TEST_LAYERS)
    message(FATAL_ERROR "tests/${file}: a test file must be in tests/<layer>/, one of the layer "
                        "folders ${OCSLAM_TEST_LAYERS} (tests/README.md)")
  endif()
endforeach()
foreach(layer ${OCSLAM_TEST_LAYERS})
  foreach(tier ${OCSLAM_TEST_TIERS})
    set(sources "")
    file(GLOB candidates CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
    foreach(file ${candidates})
      ocslam_test_tier(${file} file_tier)
      if(file_tier STREQUAL tier)
        list(APPEND sources ${file})
      endif()
    endforeach()
    if(sources)
      if(tier STREQUAL unit)
        set(target ocslam_${layer}_tests)
      else()
        set(target ocslam_${layer}_${tier}_tests)
      endif()
      ocslam_test_executable(${target} ${tier} ${sources})
    endif()
  endforeach()
endforeach()
# The PROPERTIES of gtest_discover_tests cannot carry a list, so the second label of the
# app-and-dataset tests is set by a ctest include file read after the discovered tests'.
set(labels_file "")
foreach(list ${OCSLAM_TWO_LABEL_LISTS})
  string(APPEND labels_file "if(${list})\n"
         "  set_tests_properties(\${${list}} PROPERTIES LABELS \"app;dataset\")\nendif()\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ocslam_tests_labels.cmake "${labels_file}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/ocslam_tests_labels.cmake)
# Every test executable: `cmake --build build --target ocslam_tests` builds them all.
add_custom_target(ocslam_tests DEPENDS ${OCSLAM_TEST_TARGETS})

# The report package's pytest tests (tests/python): every claim rule and the paired statistics
# on fabricated data (unit), and the cross-checks that run ocslam-table or read the committed
# reports (app). tests/python/run-pytest.sh picks a python3 that has pytest.
add_test(NAME Pytest.ReportPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run-pytest.sh -m "not app")
add_test(NAME Pytest.ReportCrossChecks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run-pytest.sh -m app)
set_tests_properties(Pytest.ReportPackage PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "OCSLAM_BUILD=${PROJECT_BINARY_DIR}")
set_tests_properties(Pytest.ReportCrossChecks PROPERTIES LABELS app TIMEOUT 300
                     ENVIRONMENT "OCSLAM_BUILD=${PROJECT_BINARY_DIR}")

# Every test file is in a layer folder, and every test case that runs an app or reads the
# datasets is in a file whose tier fits it (tests/README.md); tests/check_tiers.py reads the
# test sources.
find_program(OCSLAM_PYTHON3 NAMES python3)
if(OCSLAM_PYTHON3)
  add_test(NAME TierCheck.EveryAppAndDatasetTestHasAFittingTier
           COMMAND ${OCSLAM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_tiers.py
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(TierCheck.EveryAppAndDatasetTestHasAFittingTier PROPERTIES LABELS unit
                       TIMEOUT 60)
endif()
