# Benchmarks: ocslam-perf (the dataset and scaling table, see docs/performance.md; always built,
# tools/ocslam-report runs it) and, with OCSLAM_BUILD_BENCHMARKS=ON, ocslam-bench (Google
# Benchmark micro figures). tools/bench.sh builds and runs both.
add_library(ocslam_perf_common STATIC perf_common.cpp)
target_link_libraries(ocslam_perf_common PUBLIC ocslam::ocslam)
target_compile_definitions(ocslam_perf_common PRIVATE
  OCSLAM_DATASETS_DEFAULT="${OCSLAM_DATASETS}")

if(OCSLAM_BUILD_BENCHMARKS)
  add_executable(ocslam-bench ocslam_bench.cpp)
  target_link_libraries(ocslam-bench PRIVATE ocslam_perf_common benchmark::benchmark)
endif()

add_executable(ocslam-perf ocslam_perf.cpp perf_json.cpp perf_memory.cpp perf_scaling.cpp perf_victoria.cpp)
target_link_libraries(ocslam-perf PRIVATE ocslam_perf_common Boost::program_options
                      nlohmann_json::nlohmann_json)
