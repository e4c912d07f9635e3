cmake_minimum_required(VERSION 3.18)
project(ocslam VERSION 0.7.0 LANGUAGES CXX)

# Release by default: every figure this project prints is a timing or a long Monte-Carlo run.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUILD_TESTING "Build the GoogleTest suites" ON)
option(OCSLAM_BUILD_BENCHMARKS "Build the Google Benchmark micro benchmarks" OFF)
set(OCSLAM_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Folder holding the public datasets (victoria_park_isam/, mrclam7/, ...); the environment variable OCSLAM_DATASETS overrides it at run time")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED COMPONENTS SuiteSparse)
# The smoother's CCOLAMD ordering and SuiteSparseQR factorisation (batch/isam_like.cpp,
# batch/sparse_sqrt_information.cpp): Ceres' SuiteSparse dependency defines the targets;
# otherwise the FindSuiteSparse module Ceres installs next to its config.
if(NOT TARGET SuiteSparse::CCOLAMD OR NOT TARGET SuiteSparse::SPQR)
  list(APPEND CMAKE_MODULE_PATH ${Ceres_DIR})
  find_package(SuiteSparse REQUIRED COMPONENTS CCOLAMD SPQR CHOLMOD)
endif()
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)
# CI builds with warnings as errors (README's test command); a local build only warns.
option(OCSLAM_WERROR "Treat compiler warnings as errors" OFF)
if(OCSLAM_WERROR)
  add_compile_options(-Werror)
endif()
# GCC 12 reports false "may be used uninitialized" warnings inside Eigen for fixed-capacity
# (Dynamic with a maximum) vectors; they are not in ocslam code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
include(GNUInstallDirs)

add_subdirectory(lib)
add_subdirectory(apps)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# ocslam-perf (the scaling and dataset table, used by ocslam-report) is always built; the Google
# Benchmark micro benchmarks (ocslam-bench) only with OCSLAM_BUILD_BENCHMARKS.
if(OCSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
add_subdirectory(bench)

include(CMakePackageConfigHelpers)
install(EXPORT ocslamTargets NAMESPACE ocslam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocslam)
configure_package_config_file(cmake/ocslamConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ocslamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocslam)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ocslamConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ocslamConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ocslamConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocslam)
option(OCSLAM_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
if(OCSLAM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
