#include "ocslam/io/g2o.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"

namespace ocslam::io {
namespace {

constexpr const char* kRecords = "VERTEX_SE2, VERTEX_XY, EDGE_SE2, EDGE_SE2_XY or FIX";

/// blockdiag(C(dtheta), 1): g2o's EDGE_SE2 error is ocslam's increment error e expressed in the
/// frame of the measured pose j, i.e. M^T e (docs/formats.md, "g2o").
Eigen::Matrix3d measuredFrame(double dtheta) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M.topLeftCorner<2, 2>() = core::rotation(dtheta);
  return M;
}

template <int N>
Eigen::Matrix<double, N, N> symmetric(const Eigen::Matrix<double, N, N>& A) {
  return 0.5 * (A + A.transpose());
}

/// Reads the N (N + 1) / 2 upper-triangle entries of an information matrix starting at token
/// `first` and returns its inverse; fails unless the information is positive definite.
template <int N>
Eigen::Matrix<double, N, N> readInformation(const LineReader& in, std::size_t first,
                                            const char* record) {
  using Mat = Eigen::Matrix<double, N, N>;
  Mat info = Mat::Zero();
  std::size_t k = first;
  for (int r = 0; r < N; ++r)
    for (int c = r; c < N; ++c) {
      info(r, c) = in.number(k++, "information entry");
      info(c, r) = info(r, c);
    }
  Eigen::LLT<Mat> llt(info);
  if (llt.info() != Eigen::Success)
    in.fail(std::string(record) + " information matrix is not positive definite");
  return symmetric<N>(llt.solve(Mat::Identity()));
}

/// Fails unless the covariance a record gives is finite and positive definite with normal
/// variances (the filters invert them).
template <int N>
void checkCovariance(const LineReader& in, const Eigen::Matrix<double, N, N>& cov,
                     const char* record) {
  if (!cov.allFinite())
    in.fail(std::string(record) +
            " information has an inverse that is not finite (expected a well-conditioned "
            "positive-definite information)");
  for (int r = 0; r < N; ++r)
    if (!(cov(r, r) >= DBL_MIN)) {
      char var[32];
      std::snprintf(var, sizeof var, "%.3g", cov(r, r));
      in.fail(std::string(record) + " information gives a variance of " + var +
              " (expected variances of at least 2.2e-308)");
    }
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(cov);
  if (llt.info() != Eigen::Success)
    in.fail(std::string(record) +
            " information has an inverse that is not positive definite (ill-conditioned)");
}

/// Builds the recording record by record; one parser per record name.
class G2oLoader {
 public:
  G2oLoader(const std::string& path, const G2oOptions& options) {
    rec_.source = path;
    rec_.motion = std::make_shared<models::RelativePoseModel>();
    rec_.measurement = std::make_shared<models::CartesianModel>();
    rec_.start_cov = options.start_sigma * options.start_sigma * Eigen::Matrix3d::Identity();
  }

  void parse(const LineReader& in) {
    const std::string_view tag = in.token(0);
    if (tag == "VERTEX_SE2")
      parseVertexSe2(in);
    else if (tag == "VERTEX_XY")
      parseVertexXy(in);
    else if (tag == "EDGE_SE2")
      parseEdgeSe2(in);
    else if (tag == "EDGE_SE2_XY")
      parseEdgeSe2Xy(in);
    else if (tag == "FIX")
      parseFix(in);
    else
      in.fail("unknown record '" + std::string(tag.substr(0, 40)) + "' (expected " + kRecords +
              ")");
  }

  core::Recording finish(const LineReader& in) {
    if (chain_.empty())
      in.failAtEnd("end of file without any EDGE_SE2 odometry edge (expected " +
                   std::string(kRecords) + " records, at least one EDGE_SE2)");
    // Every pose must be on the chain; report the first one (in file order) that is not.
    int stray_line = 0, stray_id = -1;
    for (const auto& [id, v] : poses_)
      if (!chain_index_.count(id) && (stray_line == 0 || v.line < stray_line)) {
        stray_line = v.line;
        stray_id = id;
      }
    if (stray_line > 0)
      throw core::InputError(in.path(), stray_line,
                             "pose vertex " + std::to_string(stray_id) +
                                 " is not on the odometry chain (expected every VERTEX_SE2 to "
                                 "be joined to the others by EDGE_SE2 records)");
    if (fix_line_ > 0 && fix_id_ != chain_.front())
      throw core::InputError(in.path(), fix_line_,
                             "FIX " + std::to_string(fix_id_) +
                                 ": only the first pose of the odometry chain (" +
                                 std::to_string(chain_.front()) + ") can be fixed");

    rec_.start = poses_.at(chain_.front()).x;
    rec_.start(2) = core::wrapAngle(rec_.start(2));
    rec_.steps.resize(chain_.size());
    for (std::size_t k = 0; k < chain_.size(); ++k) {
      core::Step& s = rec_.steps[k];
      s.t = static_cast<double>(k);
      if (k + 1 < chain_.size()) {
        s.control = controls_[k];
        s.Q = noises_[k];
      } else {  // never applied (recording.h); the previous noise keeps Q positive definite
        s.control = ControlVec::Zero(3);
        s.Q = noises_[k - 1];
      }
    }
    for (const Sighting& o : sightings_)
      rec_.steps[chain_index_.at(o.pose)].observations.push_back(o.obs);
    return std::move(rec_);
  }

 private:
  struct PoseVertex {
    core::Pose2 x;
    int line = 0;
  };
  struct Sighting {
    int pose = 0;
    core::Observation obs;
  };

  static int readId(const LineReader& in, std::size_t i, const char* name) {
    return static_cast<int>(in.integer(i, name, 0, INT_MAX));
  }

  void declare(const LineReader& in, int id) {
    const auto first = vertex_lines_.find(id);
    if (first != vertex_lines_.end())
      in.fail("vertex id " + std::to_string(id) + " is declared twice (first at line " +
              std::to_string(first->second) + "; expected each vertex id once)");
    vertex_lines_[id] = in.lineNumber();
  }

  void requirePose(const LineReader& in, int id, const char* what) const {
    if (poses_.count(id)) return;
    if (landmarks_.count(id))
      in.fail(std::string(what) + " " + std::to_string(id) +
              " is a VERTEX_XY (expected a VERTEX_SE2)");
    in.fail(std::string(what) + " " + std::to_string(id) +
            " is not declared (expected a VERTEX_SE2 record before the edge)");
  }

  void parseVertexSe2(const LineReader& in) {
    in.expectFields(5, "VERTEX_SE2 id x y theta");
    const int id = readId(in, 1, "vertex id");
    PoseVertex v;
    v.x << in.coordinate(2, "x"), in.coordinate(3, "y"),
        in.bounded(4, "theta", -kMaxRate, kMaxRate, "rad");
    v.line = in.lineNumber();
    declare(in, id);
    poses_[id] = v;
  }

  void parseVertexXy(const LineReader& in) {
    in.expectFields(4, "VERTEX_XY id x y");
    const int id = readId(in, 1, "vertex id");
    in.coordinate(2, "x");
    in.coordinate(3, "y");
    declare(in, id);
    landmarks_[id] = in.lineNumber();
  }

  void parseEdgeSe2(const LineReader& in) {
    in.expectFields(12, "EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33");
    const int i = readId(in, 1, "pose id i");
    const int j = readId(in, 2, "pose id j");
    ControlVec o(3);
    o << in.coordinate(3, "dx"), in.coordinate(4, "dy"),
        in.bounded(5, "dtheta", -kMaxRate, kMaxRate, "rad");
    const Eigen::Matrix3d cov_g2o = readInformation<3>(in, 6, "EDGE_SE2");
    // g2o's error is in the measured pose's frame; ocslam's increment error in pose i's frame.
    const Eigen::Matrix3d M = measuredFrame(o(2));
    const Eigen::Matrix3d Q = symmetric<3>(M * cov_g2o * M.transpose());
    checkCovariance<3>(in, Q, "EDGE_SE2");

    requirePose(in, i, "EDGE_SE2 vertex i =");
    requirePose(in, j, "EDGE_SE2 vertex j =");
    if (chain_.empty()) {
      addToChain(i);
    } else if (i != chain_.back()) {
      in.fail("EDGE_SE2 must continue the odometry chain: expected i = " +
              std::to_string(chain_.back()) + " (the previous EDGE_SE2's j), found " +
              std::to_string(i) + " (loop closures between poses are not supported)");
    }
    if (j == i) in.fail("EDGE_SE2 from pose " + std::to_string(i) + " to itself");
    if (chain_index_.count(j))
      in.fail("EDGE_SE2 returns to pose " + std::to_string(j) +
              ", which is already on the odometry chain (only a single chain is supported)");
    addToChain(j);
    controls_.push_back(o);
    noises_.push_back(Q);
  }

  void parseEdgeSe2Xy(const LineReader& in) {
    in.expectFields(8, "EDGE_SE2_XY i l x y I11 I12 I22");
    const int i = readId(in, 1, "pose id i");
    const int l = readId(in, 2, "landmark id l");
    MeasVec z(2);
    z << in.coordinate(3, "x"), in.coordinate(4, "y");
    const Eigen::Matrix2d R = readInformation<2>(in, 5, "EDGE_SE2_XY");
    checkCovariance<2>(in, R, "EDGE_SE2_XY");
    requirePose(in, i, "EDGE_SE2_XY vertex i =");
    if (!landmarks_.count(l))
      in.fail("EDGE_SE2_XY vertex l = " + std::to_string(l) +
              (poses_.count(l) ? " is a VERTEX_SE2 (expected a VERTEX_XY)"
                               : " is not declared (expected a VERTEX_XY record before the edge)"));
    Sighting s;
    s.pose = i;
    s.obs.landmark_id = l;
    s.obs.z = z;
    s.obs.R = R;
    s.obs.line = in.lineNumber();
    sightings_.push_back(s);
  }

  void parseFix(const LineReader& in) {
    in.expectFields(2, "FIX id");
    const int id = readId(in, 1, "vertex id");
    requirePose(in, id, "FIX vertex");
    if (fix_line_ > 0) in.fail("a second FIX record (expected at most one, for the first pose)");
    fix_id_ = id;
    fix_line_ = in.lineNumber();
  }

  void addToChain(int id) {
    chain_index_[id] = static_cast<int>(chain_.size());
    chain_.push_back(id);
  }

  core::Recording rec_;
  std::unordered_map<int, int> vertex_lines_;  // every vertex id -> its line
  std::unordered_map<int, PoseVertex> poses_;
  std::unordered_map<int, int> landmarks_;  // landmark vertex id -> its line
  std::vector<int> chain_;                  // pose ids in chain order
  std::unordered_map<int, int> chain_index_;
  std::vector<ControlVec> controls_;
  std::vector<Eigen::Matrix3d> noises_;
  std::vector<Sighting> sightings_;
  int fix_id_ = -1, fix_line_ = 0;
};

// ---- writing ----------------------------------------------------------------------------

/// Shortest decimal text that reads back to exactly x; the loader refuses what it cannot read.
void appendNumber(std::string* out, double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("g2o: a number is not finite");
  if (x != 0.0 && std::abs(x) < DBL_MIN) throw std::invalid_argument("g2o: a number is subnormal");
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, x);
  out->push_back(' ');
  out->append(buf, result.ptr);
}

template <typename Matrix>
void appendUpper(std::string* out, const Matrix& A) {
  for (int r = 0; r < A.rows(); ++r)
    for (int c = r; c < A.cols(); ++c) appendNumber(out, A(r, c));
}

const char* verticesName(G2oVertices v) {
  switch (v) {
    case G2oVertices::kDeadReckoning:
      return "dead reckoning (controls integrated from START; landmarks at their first sighting)";
    case G2oVertices::kTruth:
      return "the recording's truth";
    case G2oVertices::kEstimates:
      return "the given estimates (a MAP reference)";
  }
  return "?";
}

}  // namespace

core::Recording loadG2o(const std::string& path, const G2oOptions& options) {
  if (!(options.start_sigma > 0.0)) throw core::InputError(path, 0, "start_sigma must be positive");
  LineReader in(path);
  G2oLoader loader(path, options);
  while (in.next()) loader.parse(in);
  return loader.finish(in);
}

G2oPoseEdge g2oPoseEdge(const core::MotionModel& motion, const ControlVec& o, const ControlCov& Q,
                        double dt, double lateral_sigma) {
  const core::BodyIncrement inc = motion.increment(o, dt);
  const ControlJac D = motion.incrementJacobian(o, dt);
  const Eigen::Matrix3d S = symmetric<3>(D * Q * D.transpose());
  if (!S.allFinite()) throw std::invalid_argument("g2o: an odometry covariance is not finite");
  const double floor = lateral_sigma * lateral_sigma;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
  Eigen::Matrix3d info;
  if (eig.eigenvalues().minCoeff() >= floor) {
    info = S.llt().solve(Eigen::Matrix3d::Identity());
  } else {
    const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(floor);
    info = eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  }
  G2oPoseEdge edge;
  edge.measurement << inc.d, inc.dphi;
  const Eigen::Matrix3d M = measuredFrame(inc.dphi);
  edge.information = symmetric<3>(M.transpose() * symmetric<3>(info) * M);
  if (!edge.information.allFinite())
    throw std::invalid_argument("g2o: an odometry information is not finite");
  return edge;
}

G2oPointEdge g2oPointEdge(const core::MeasurementModel& measurement, const MeasVec& z,
                          const MeasCov& R) {
  if (!measurement.invertible() || measurement.dim() != 2)
    throw std::invalid_argument("g2o: the " + measurement.name() +
                                " measurement does not give a landmark position (EDGE_SE2_XY "
                                "needs an invertible 2-D measurement)");
  G2oPointEdge edge;
  edge.measurement = measurement.toRelative(z);
  const Eigen::Matrix2d A = measurement.jacobianRelative(edge.measurement);
  const Eigen::Matrix2d R2 = R;
  const Eigen::Matrix2d R_inv = R2.llt().solve(Eigen::Matrix2d::Identity());
  edge.information = symmetric<2>(A.transpose() * symmetric<2>(R_inv) * A);
  if (!edge.information.allFinite())
    throw std::invalid_argument("g2o: a measurement information is not finite");
  return edge;
}

std::string g2oText(const core::Recording& rec, const G2oWriteOptions& options) {
  if (!rec.motion || !rec.measurement)
    throw std::invalid_argument("g2o: the recording has no motion or measurement model");
  if (rec.steps.size() < 2)
    throw std::invalid_argument("g2o: the recording has fewer than 2 poses");
  const std::size_t n = rec.steps.size();

  // Landmark ids N, N+1, ... by increasing recording id; each with the step of its first sighting.
  std::map<int, std::pair<std::size_t, const core::Observation*>> first_sighting;
  for (std::size_t k = 0; k < n; ++k)
    for (const core::Observation& o : rec.steps[k].observations) {
      if (o.landmark_id < 0)
        throw std::invalid_argument(
            "g2o: step " + std::to_string(k) +
            " has an observation without a landmark id (g2o needs known correspondences)");
      first_sighting.emplace(o.landmark_id, std::make_pair(k, &o));
    }
  if (!first_sighting.empty() && (!rec.measurement->invertible() || rec.measurement->dim() != 2))
    throw std::invalid_argument("g2o: the " + rec.measurement->name() +
                                " measurement does not give a landmark position (EDGE_SE2_XY "
                                "needs an invertible 2-D measurement)");

  std::vector<core::Pose2> poses;
  std::map<int, Eigen::Vector2d> points;
  switch (options.vertices) {
    case G2oVertices::kDeadReckoning:
      poses.push_back(rec.start);
      for (std::size_t k = 0; k + 1 < n; ++k)
        poses.push_back(rec.motion->propagate(poses.back(), rec.steps[k].control,
                                              rec.steps[k + 1].t - rec.steps[k].t));
      break;
    case G2oVertices::kTruth:
      if (!rec.hasTruth()) throw std::invalid_argument("g2o: the recording has no truth");
      poses = rec.truth;
      points = rec.truth_landmarks;
      break;
    case G2oVertices::kEstimates:
      if (options.poses.size() != n)
        throw std::invalid_argument("g2o: expected " + std::to_string(n) +
                                    " pose estimates (one per step), found " +
                                    std::to_string(options.poses.size()));
      poses = options.poses;
      for (const auto& [id, seen] : first_sighting) {
        const auto p = options.landmarks.find(id);
        if (p == options.landmarks.end())
          throw std::invalid_argument("g2o: no estimate of landmark " + std::to_string(id));
        points[id] = p->second;
      }
      break;
  }
  for (const auto& [id, seen] : first_sighting)
    if (!points.count(id)) points[id] = rec.measurement->inverse(poses[seen.first], seen.second->z);

  std::map<int, int> vertex_of;  // recording landmark id -> g2o vertex id
  for (const auto& [id, seen] : first_sighting)
    vertex_of[id] = static_cast<int>(n + vertex_of.size());

  std::string out;
  out += "# g2o 2-D landmark SLAM graph written by ocslam (docs/formats.md, \"g2o\")\n";
  out += "# source: " + rec.source.substr(0, 200) + "\n";
  out += "# motion " + rec.motion->name() + ", measurement " + rec.measurement->name() +
         "; poses 0.." + std::to_string(n - 1) + ", landmarks from " + std::to_string(n) + "\n";
  out += std::string("# vertices at ") + verticesName(options.vertices) + "\n";
  if (rec.motion->name() != "relative-pose")
    out += "# EDGE_SE2: the " + rec.motion->name() +
           " increment at the measured control, its covariance linearised there (lossy)\n";
  if (rec.measurement->name() != "cartesian")
    out += "# EDGE_SE2_XY: the " + rec.measurement->name() +
           " measurement as a point, its covariance linearised there (lossy)\n";
  std::string comment = options.comment;
  while (!comment.empty()) {
    const std::size_t end = comment.find('\n');
    out += "# " + comment.substr(0, end) + "\n";
    comment = end == std::string::npos ? "" : comment.substr(end + 1);
  }
  for (std::size_t k = 0; k < n; ++k) {
    out += "VERTEX_SE2 " + std::to_string(k);
    appendNumber(&out, poses[k](0));
    appendNumber(&out, poses[k](1));
    appendNumber(&out, core::wrapAngle(poses[k](2)));
    out += '\n';
  }
  for (const auto& [id, p] : points) {
    if (!vertex_of.count(id)) continue;  // a truth landmark that is never observed
    out += "VERTEX_XY " + std::to_string(vertex_of.at(id));
    appendNumber(&out, p(0));
    appendNumber(&out, p(1));
    out += '\n';
  }
  out += "FIX 0\n";
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const core::Step& from = rec.steps[k - 1];
      const G2oPoseEdge e = g2oPoseEdge(*rec.motion, from.control, from.Q, rec.steps[k].t - from.t,
                                        options.lateral_sigma);
      out += "EDGE_SE2 " + std::to_string(k - 1) + " " + std::to_string(k);
      for (int i = 0; i < 3; ++i) appendNumber(&out, e.measurement(i));
      appendUpper(&out, e.information);
      out += '\n';
    }
    for (const core::Observation& o : rec.steps[k].observations) {
      const G2oPointEdge e = g2oPointEdge(*rec.measurement, o.z, o.R);
      out += "EDGE_SE2_XY " + std::to_string(k) + " " + std::to_string(vertex_of.at(o.landmark_id));
      appendNumber(&out, e.measurement(0));
      appendNumber(&out, e.measurement(1));
      appendUpper(&out, e.information);
      out += '\n';
    }
  }
  return out;
}

void writeG2o(const core::Recording& recording, const std::string& path,
              const G2oWriteOptions& options) {
  const std::string text = g2oText(recording, options);
  AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace ocslam::io
