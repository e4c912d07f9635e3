# A custom estimator built against an installed ocslam (docs/extending.md):
#   cmake -S examples/custom_estimator -B build-example -DCMAKE_PREFIX_PATH=<ocslam prefix>
#   cmake --build build-example && build-example/custom_estimator data/indoor.clog
cmake_minimum_required(VERSION 3.16)
project(ocslam_custom_estimator LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ocslam 0.3 REQUIRED)
add_executable(custom_estimator main.cpp inflated_noise_ekf.cpp)
target_link_libraries(custom_estimator PRIVATE ocslam::ocslam)
