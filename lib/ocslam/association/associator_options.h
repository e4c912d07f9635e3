#pragma once
// What the data association is asked and what it answers (docs/association.md): its options,
// its counters and the decision it takes for each observation. Shared by
// association::DataAssociator and its parts (association::Jcbb, association::CandidateTracker).

#include <cstdint>

namespace ocslam::association {

enum class AssociationMethod { kNearestNeighbour, kJointCompatibility };

struct AssociatorOptions {
  AssociationMethod method = AssociationMethod::kJointCompatibility;
  /// Pairing gate: chi-square quantile (m degrees of freedom; m * pairings for JCBB).
  double gate_probability = 0.99;
  /// An unpaired observation starts or extends a candidate only when its d2 to every mapped
  /// landmark exceeds this chi-square quantile (m dof); in between it is dropped as ambiguous.
  double new_landmark_probability = 0.9999;
  /// JCBB only for frames with at most this many individually compatible observations.
  int jcbb_max_observations = 20;
  /// JCBB search budget (hypothesis extensions tried) per frame; beyond it, nearest neighbour.
  std::int64_t jcbb_max_nodes = 100000;
  /// Sightings (the first included) that make a candidate a landmark ...
  int confirmations = 3;
  /// ... within this many consecutive frames from its first sighting.
  int provisional_window = 5;
  /// Optional extra test for candidate sightings: Euclidean distance in m (<= 0: not used).
  double candidate_max_distance = 0.0;
};

struct AssociatorCounters {
  std::int64_t frames = 0;               ///< associate() calls
  std::int64_t observations = 0;         ///< observations seen by associate()
  std::int64_t matched = 0;              ///< paired with a mapped landmark
  std::int64_t new_landmarks = 0;        ///< candidates confirmed, each a new id for the filter
  std::int64_t candidates_started = 0;   ///< newcomers that started a candidate
  std::int64_t candidate_sightings = 0;  ///< newcomers that extended a candidate, not confirming
  std::int64_t clutter_dropped = 0;      ///< candidates that expired unconfirmed
  std::int64_t ambiguous_dropped = 0;    ///< observations dropped as ambiguous
  std::int64_t jcbb_frames = 0;          ///< frames paired by JCBB
  std::int64_t nn_fallback_frames = 0;   ///< JCBB frames that fell back to nearest neighbour
};

/// What associate() decided for one observation.
enum class Decision : std::uint8_t {
  kMatched,      ///< paired with a mapped landmark
  kNewLandmark,  ///< confirmed a candidate: a new id, the filter initialises it
  kProvisional,  ///< started or extended a candidate: not given to the filter
  kAmbiguous     ///< dropped
};

}  // namespace ocslam::association
