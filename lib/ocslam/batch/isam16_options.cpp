#include "ocslam/batch/isam16_options.h"

#include <stdexcept>

namespace ocslam::batch {

void validate(const Isam16Options& options) {
  if (options.mod_batch < 1) throw std::invalid_argument("isam-1.6: mod_batch < 1");
  if (options.mod_solve < 1) throw std::invalid_argument("isam-1.6: mod_solve < 1");
  if (!(options.pose0_sqrt_information > 0.0))
    throw std::invalid_argument("isam-1.6: pose0_sqrt_information <= 0");
  if (!(options.lateral_sigma > 0.0)) throw std::invalid_argument("isam-1.6: lateral_sigma <= 0");
}

}  // namespace ocslam::batch
