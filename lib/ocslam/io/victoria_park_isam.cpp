#include "ocslam/io/victoria_park_isam.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cfloat>
#include <climits>
#include <cstdio>
#include <memory>
#include <set>
#include <unordered_map>

#include "ocslam/core/input_error.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"

namespace ocslam::io {

std::optional<NoiseFormat> noiseFormatFromName(std::string_view name) {
  if (name == "covariance") return NoiseFormat::Covariance;
  if (name == "sqrt-information") return NoiseFormat::SqrtInformation;
  return std::nullopt;
}

const char* noiseFormatName(NoiseFormat format) {
  return format == NoiseFormat::Covariance ? "covariance" : "sqrt-information";
}

namespace {

constexpr std::size_t kOdometryFields = 12;  // tag, i, j, dx, dy, dth, 6 matrix entries
constexpr std::size_t kLandmarkFields = 8;   // tag, i, l, x, y, 3 matrix entries

/// Reads the N (N + 1) / 2 upper-triangle entries starting at token `first` and returns the
/// covariance they describe in `format`. Fails unless it is symmetric positive definite.
template <int N>
Eigen::Matrix<double, N, N> readNoise(const LineReader& in, std::size_t first, NoiseFormat format,
                                      const char* record) {
  using Mat = Eigen::Matrix<double, N, N>;
  Mat upper = Mat::Zero();
  std::size_t k = first;
  for (int r = 0; r < N; ++r)
    for (int c = r; c < N; ++c) upper(r, c) = in.number(k++, "noise matrix entry");

  Mat cov;
  if (format == NoiseFormat::Covariance) {
    cov = upper.template selfadjointView<Eigen::Upper>();
  } else {
    // Sigma = (R^T R)^-1 = R^-1 R^-T; R must be invertible (non-zero diagonal).
    for (int r = 0; r < N; ++r)
      if (upper(r, r) == 0.0)
        in.fail(std::string(record) +
                " square-root information matrix is singular (zero on its diagonal)");
    const Mat R_inv = upper.template triangularView<Eigen::Upper>().solve(Mat::Identity());
    cov = R_inv * R_inv.transpose();
    cov = 0.5 * (cov + cov.transpose()).eval();
  }
  Eigen::LLT<Mat> llt(cov);
  if (llt.info() != Eigen::Success || !cov.allFinite())
    in.fail(std::string(record) + " noise (" + noiseFormatName(format) +
            ") is not positive definite");
  // The filters invert these variances: a subnormal one (from a huge square-root information
  // entry) would give an infinite information.
  for (int r = 0; r < N; ++r)
    if (!(cov(r, r) >= DBL_MIN)) {
      char var[32];
      std::snprintf(var, sizeof var, "%.3g", cov(r, r));
      in.fail(std::string(record) + " noise (" + noiseFormatName(format) +
              ") gives a variance of " + var + " (expected variances of at least 2.2e-308)");
    }
  return cov;
}

/// Builds the recording record by record; one parser per tag.
class GraphBuilder {
 public:
  GraphBuilder(const std::string& path, const VictoriaGraphOptions& options) : options_(options) {
    rec_.source = path;
    rec_.motion = std::make_shared<models::RelativePoseModel>();
    rec_.measurement = std::make_shared<models::CartesianModel>();
    rec_.start = core::Pose2::Zero();
    rec_.start_cov = options.start_sigma * options.start_sigma * Eigen::Matrix3d::Identity();
  }

  /// Parses one ODOMETRY record; false when the pose limit is reached and reading should stop.
  bool parseOdometry(const LineReader& in) {
    in.expectFields(kOdometryFields, "ODOMETRY i j dx dy dth c1..c6");
    const int i = readId(in, 1, "pose id i");
    const int j = readId(in, 2, "pose id j");
    ControlVec o(3);
    o << in.coordinate(3, "dx"), in.coordinate(4, "dy"),
        in.bounded(5, "dth", -kMaxRate, kMaxRate, "rad");
    const Eigen::Matrix3d Q = readNoise<3>(in, 6, options_.noise, "ODOMETRY");

    if (rec_.steps.empty()) {
      if (landmark_ids_.count(i)) in.fail(idClash("pose", i));
      addPose(i);
    } else if (i != last_pose_id_) {
      in.fail("ODOMETRY must continue the chain: expected i = " + std::to_string(last_pose_id_) +
              " (the previous record's j), found " + std::to_string(i));
    }
    core::Step& from = rec_.steps.back();
    from.control = o;
    from.Q = Q;
    if (options_.max_poses > 0 && static_cast<int>(rec_.steps.size()) >= options_.max_poses)
      return false;

    if (j == i) in.fail("ODOMETRY from pose " + std::to_string(i) + " to itself");
    if (pose_step_.count(j))
      in.fail("ODOMETRY returns to pose " + std::to_string(j) +
              ", which is already in the chain (only a single chain is supported)");
    if (landmark_ids_.count(j)) in.fail(idClash("pose", j));
    addPose(j);
    return true;
  }

  void parseLandmark(const LineReader& in) {
    in.expectFields(kLandmarkFields, "LANDMARK i l x y d1 d2 d3");
    const int i = readId(in, 1, "pose id i");
    const int l = readId(in, 2, "landmark id l");
    MeasVec z(2);
    z << in.coordinate(3, "x"), in.coordinate(4, "y");
    const Eigen::Matrix2d R = readNoise<2>(in, 5, options_.noise, "LANDMARK");

    const auto pose = pose_step_.find(i);
    if (pose == pose_step_.end())
      in.fail("LANDMARK refers to pose " + std::to_string(i) +
              ", which no earlier ODOMETRY record has introduced");
    if (pose_step_.count(l)) in.fail(idClash("landmark", l));
    landmark_ids_.insert(l);

    core::Observation obs;
    obs.landmark_id = l;
    obs.z = z;
    obs.R = R;
    obs.line = in.lineNumber();
    rec_.steps[pose->second].observations.push_back(obs);
  }

  /// Completes the last step (no ODOMETRY leaves it when the whole chain was read).
  core::Recording finish(const LineReader& in) {
    if (rec_.steps.empty()) in.failAtEnd("expected ODOMETRY and LANDMARK records, found none");
    core::Step& last = rec_.steps.back();
    if (last.control.size() == 0) {
      // The last control is never applied (recording.h); keep it zero with the previous noise
      // so that every step's Q stays positive definite.
      last.control = ControlVec::Zero(3);
      last.Q = rec_.steps[rec_.steps.size() - 2].Q;
    }
    return std::move(rec_);
  }

 private:
  static int readId(const LineReader& in, std::size_t i, const char* name) {
    return static_cast<int>(in.integer(i, name, 0, INT_MAX));
  }

  static std::string idClash(const char* as, int id) {
    return std::string("id ") + std::to_string(id) + " used as a " + as +
           " id is already the id of a " + (std::string(as) == "pose" ? "landmark" : "pose") +
           " (poses and landmarks share one id space)";
  }

  void addPose(int id) {
    pose_step_[id] = static_cast<int>(rec_.steps.size());
    core::Step step;
    step.t = static_cast<double>(rec_.steps.size());
    rec_.steps.push_back(step);
    last_pose_id_ = id;
  }

  VictoriaGraphOptions options_;
  core::Recording rec_;
  std::unordered_map<int, int> pose_step_;  // pose id -> step index
  std::set<int> landmark_ids_;
  int last_pose_id_ = -1;
};

}  // namespace

core::Recording loadVictoriaParkGraph(const std::string& path,
                                      const VictoriaGraphOptions& options) {
  if (options.max_poses == 0 || options.max_poses < -1)
    throw core::InputError(path, 0, "max_poses must be positive or -1 (all)");
  if (!(options.start_sigma > 0.0)) throw core::InputError(path, 0, "start_sigma must be positive");

  LineReader in(path);
  GraphBuilder builder(path, options);
  while (in.next()) {
    const std::string_view tag = in.token(0);
    if (tag == "ODOMETRY") {
      if (!builder.parseOdometry(in)) break;
    } else if (tag == "LANDMARK") {
      builder.parseLandmark(in);
    } else {
      in.fail("unknown record '" + std::string(tag.substr(0, 40)) +
              "' (expected ODOMETRY or LANDMARK)");
    }
  }
  return builder.finish(in);
}

}  // namespace ocslam::io
