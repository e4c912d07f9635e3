#include "ocslam/core/cpu_clock.h"

#include <time.h>

namespace ocslam::core {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  constexpr double kSecondsPerNanosecond = 1e-9;
  return static_cast<double>(ts.tv_sec) + kSecondsPerNanosecond * static_cast<double>(ts.tv_nsec);
}

}  // namespace ocslam::core
