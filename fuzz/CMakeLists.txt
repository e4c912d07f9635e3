# libFuzzer targets, one per loader: fuzz_corner_log, fuzz_victoria_isam, fuzz_victoria_raw,
# fuzz_mrclam, fuzz_reference, fuzz_g2o, and the JSON readers of ocslam-table fuzz_results and
# fuzz_partial (docs/reliability.md). They need clang with libFuzzer
# (Debian: clang-14 and libclang-rt-14-dev); tools/fuzz.sh FORMAT SECONDS configures build-fuzz
# with them and runs one target. The sources the loaders use are compiled a second time here,
# with coverage instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer, into
# ocslam_fuzz_lib, linked before the regular ocslam library, which supplies what the loaders
# reach only indirectly (compiled uninstrumented, it is not fuzzed). The JSON targets add the
# readers and writers of output/ they go through, with the statistics of eval/ and the report
# rows of replay/ (the rest of those layers stays uninstrumented). The regular library and apps
# are otherwise unaffected.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OCSLAM_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14, or use tools/fuzz.sh")
endif()

set(OCSLAM_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer)
set(lib ${PROJECT_SOURCE_DIR}/lib/ocslam)
file(GLOB OCSLAM_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS ${lib}/io/*.cpp ${lib}/core/*.cpp
     ${lib}/models/*.cpp)
list(APPEND OCSLAM_FUZZ_LIB_SOURCES ${lib}/output/result_table.cpp
     ${lib}/output/monte_carlo_partial.cpp ${lib}/output/accumulator_json.cpp
     ${lib}/output/monte_carlo_files.cpp
     ${lib}/eval/exact_sum.cpp ${lib}/eval/truth_metrics.cpp ${lib}/eval/run_statistics.cpp
     ${lib}/replay/monte_carlo_report.cpp)
add_library(ocslam_fuzz_lib STATIC ${OCSLAM_FUZZ_LIB_SOURCES})
target_include_directories(ocslam_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(ocslam_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link
                       PUBLIC ${OCSLAM_FUZZ_SANITIZERS})
target_link_options(ocslam_fuzz_lib PUBLIC -fsanitize=address,undefined)
target_link_libraries(ocslam_fuzz_lib PUBLIC ocslam::ocslam Eigen3::Eigen Threads::Threads
                      nlohmann_json::nlohmann_json Ceres::ceres)

# format name (the corpus folder) : fuzz::Target enumerator
set(OCSLAM_FUZZ_TARGETS corner-log:kCornerLog victoria-isam:kVictoriaIsam
    victoria-raw:kVictoriaRaw mrclam:kMrclam reference:kReference results:kResults
    partial:kPartial g2o:kG2o)
foreach(pair ${OCSLAM_FUZZ_TARGETS})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 format)
  list(GET pair 1 enumerator)
  string(REPLACE "-" "_" id ${format})
  add_executable(fuzz_${id} fuzz_loader.cpp)
  target_compile_definitions(fuzz_${id} PRIVATE OCSLAM_FUZZ_TARGET=${enumerator})
  target_compile_options(fuzz_${id} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${id} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${id} PRIVATE ocslam_fuzz_lib)
  if(BUILD_TESTING)
    # Smoke run (ctest only in a fuzzer build): 20000 inputs mutated from the committed corpus;
    # new inputs go to a scratch folder of the build tree, never into the sources.
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke/${format})
    file(MAKE_DIRECTORY ${scratch})
    add_test(NAME fuzz_smoke_${id}
             COMMAND fuzz_${id} -runs=20000 -seed=1 -timeout=10 -rss_limit_mb=2048
                     -dict=${CMAKE_CURRENT_SOURCE_DIR}/dicts/${format}.dict
                     ${scratch} ${PROJECT_SOURCE_DIR}/tests/corpus/${format})
    set_tests_properties(fuzz_smoke_${id} PROPERTIES TIMEOUT 300)
  endif()
endforeach()
