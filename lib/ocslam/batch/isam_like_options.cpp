#include "ocslam/batch/isam_like_options.h"

#include <stdexcept>

namespace ocslam::batch {

void validate(const IsamLikeOptions& options) {
  if (options.batch_every < 1) throw std::invalid_argument("isam-like: batch_every < 1");
  if (options.max_period < 1) throw std::invalid_argument("isam-like: max_period < 1");
  if (options.gauss_newton_iterations < 1)
    throw std::invalid_argument("isam-like: gauss_newton_iterations < 1");
  if (!(options.step_tolerance > 0.0))
    throw std::invalid_argument("isam-like: step_tolerance <= 0");
  if (!(options.accuracy >= 0.0)) throw std::invalid_argument("isam-like: accuracy < 0");
  if (!(options.lateral_sigma > 0.0)) throw std::invalid_argument("isam-like: lateral_sigma <= 0");
  if (!(options.lateral_sigma_step > 1.0))
    throw std::invalid_argument("isam-like: lateral_sigma_step must be > 1");
}

}  // namespace ocslam::batch
