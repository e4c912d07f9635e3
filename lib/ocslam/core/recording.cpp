#include "ocslam/core/recording.h"

#include <set>

namespace ocslam::core {

std::size_t Recording::measurementCount() const {
  std::size_t n = 0;
  for (const Step& s : steps) n += s.observations.size();
  return n;
}

std::size_t Recording::landmarkCount() const {
  std::set<int> ids;
  for (const Step& s : steps)
    for (const Observation& o : s.observations) ids.insert(o.landmark_id);
  return ids.size();
}

}  // namespace ocslam::core
