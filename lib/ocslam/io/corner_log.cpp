#include "ocslam/io/corner_log.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"

namespace ocslam::io {
namespace {

std::string str(std::string_view s) { return std::string(s); }

/// Shortest decimal text that parses back to exactly `x` (std::to_chars round-trip guarantee).
void appendNumber(std::string* out, double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("writeCornerLog: a number is not finite");
  if (x != 0.0 && std::abs(x) < DBL_MIN)  // the loader rejects subnormals (strtod underflow)
    throw std::invalid_argument("writeCornerLog: a number is subnormal");
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, x);
  out->append(buf, result.ptr);
}

std::string numberText(double x) {
  std::string s;
  appendNumber(&s, x);
  return s;
}

/// Reads one corner log. Each on* method handles one record type on the current line.
class CornerLogParser {
 public:
  explicit CornerLogParser(const std::string& path) : in_(path) {}

  core::Recording parse() {
    rec_.source = in_.path();
    rec_.motion = std::make_shared<models::UnicycleModel>();
    rec_.measurement = std::make_shared<models::RangeBearingModel>();
    readFormatLine();
    while (in_.next()) {
      const std::string_view record = in_.token(0);
      if (record == "ODOM") {
        onOdom();
      } else if (record == "CORNER") {
        onCorner();
      } else if (record == "TRUTH") {
        onTruth();
      } else if (record == "START") {
        onStart();
      } else if (record == "KNOWN") {
        onKnown();
      } else if (record == "TRUTH_CORNER") {
        onTruthCorner();
      } else if (record == "FORMAT") {
        in_.fail("a second FORMAT record (expected '" + std::string(kCornerLogFormatLine) +
                 "' once, as the first record)");
      } else {
        in_.fail("unknown record '" + str(record.substr(0, 40)) +
                 "' (expected START, ODOM, CORNER, KNOWN, TRUTH or TRUTH_CORNER)");
      }
    }
    finish();
    return std::move(rec_);
  }

 private:
  void readFormatLine() {
    if (!in_.next())
      in_.failAtEnd("end of file: expected '" + std::string(kCornerLogFormatLine) +
                    "' as the first record");
    const auto& tok = in_.tokens();
    if (tok[0] != "FORMAT")
      in_.fail("expected '" + std::string(kCornerLogFormatLine) + "' as the first record, found '" +
               str(tok[0].substr(0, 40)) + "'");
    if (tok.size() != 3 || tok[1] != "corner-log" || tok[2] != "1")
      in_.fail("unsupported format line: expected exactly '" + std::string(kCornerLogFormatLine) +
               "'");
  }

  /// Field i as a time; times of START, ODOM, CORNER and TRUTH never decrease.
  double timeField(std::size_t i) {
    const double t = in_.time(i, "t");
    if (have_time_ && t < last_time_)
      in_.fail("time " + str(in_.token(i)) + " decreases (expected >= " + numberText(last_time_) +
               ", the time on line " + std::to_string(last_time_line_) + ")");
    have_time_ = true;
    last_time_ = t;
    last_time_line_ = in_.lineNumber();
    return t;
  }

  /// Field i as a standard deviation: positive, and its square (the variance the filters use
  /// and invert) a normal double, i.e. about 1.5e-154 <= s <= 1.3e154.
  double sigmaField(std::size_t i, const char* name) {
    const double s = in_.positive(i, name);
    const double var = s * s;
    if (!(var >= DBL_MIN) || !std::isfinite(var))
      in_.fail(std::string(name) + " = " + str(in_.token(i)) +
               " is out of range (expected a standard deviation between 1.5e-154 and 1.3e154, "
               "whose square is a normal double)");
    return s;
  }

  int idField(std::size_t i) { return static_cast<int>(in_.integer(i, "id", 0, INT_MAX)); }

  // START t x y phi sx sy sphi
  void onStart() {
    in_.expectFields(8, "START t x y phi sx sy sphi");
    if (start_line_ != 0)
      in_.fail(
          "duplicate START (expected exactly one START, before the first ODOM; the first is "
          "on line " +
          std::to_string(start_line_) + ")");
    start_time_ = timeField(1);
    rec_.start = core::Pose2(in_.coordinate(2, "x"), in_.coordinate(3, "y"),
                             core::wrapAngle(in_.number(4, "phi")));
    const double sx = sigmaField(5, "sx"), sy = sigmaField(6, "sy"), sphi = sigmaField(7, "sphi");
    rec_.start_cov = Eigen::Vector3d(sx * sx, sy * sy, sphi * sphi).asDiagonal();
    start_line_ = in_.lineNumber();
  }

  // ODOM t v w sv sw
  void onOdom() {
    in_.expectFields(6, "ODOM t v w sv sw");
    if (start_line_ == 0)
      in_.fail("ODOM before START (expected exactly one START before the first ODOM)");
    const double t = timeField(1);
    if (rec_.steps.empty() && t != start_time_)
      in_.fail("the first ODOM time " + str(in_.token(1)) + " differs from the START time " +
               numberText(start_time_) +
               " (expected equal: START is the pose at the first ODOM time)");
    if (!rec_.steps.empty() && !(t > rec_.steps.back().t))
      in_.fail("ODOM time " + str(in_.token(1)) +
               " repeats the previous ODOM time (expected a strictly increasing ODOM time)");
    if (!rec_.steps.empty() && !std::isfinite(t - rec_.steps.back().t))
      in_.fail("ODOM time " + str(in_.token(1)) + " is too far from the previous ODOM time " +
               numberText(rec_.steps.back().t) + " (expected a finite time step)");
    core::Step step;
    step.t = t;
    step.control.resize(2);
    step.control << in_.rate(2, "v"), in_.rate(3, "w");
    const double sv = sigmaField(4, "sv"), sw = sigmaField(5, "sw");
    step.Q = Eigen::Vector2d(sv * sv, sw * sw).asDiagonal();
    rec_.steps.push_back(std::move(step));
    odom_lines_.push_back(in_.lineNumber());
    truth_lines_.push_back(0);
    truth_.push_back(core::Pose2::Zero());
  }

  // CORNER t id range bearing sr sb
  void onCorner() {
    in_.expectFields(7, "CORNER t id range bearing sr sb");
    if (rec_.steps.empty()) in_.fail("CORNER before the first ODOM (expected its ODOM line first)");
    const double t = timeField(1);
    if (t != rec_.steps.back().t)
      in_.fail("CORNER time " + str(in_.token(1)) + " differs from the most recent ODOM time " +
               numberText(rec_.steps.back().t) + " (line " + std::to_string(odom_lines_.back()) +
               "; expected equal)");
    core::Observation obs;
    obs.landmark_id = idField(2);
    const double range = in_.range(3, "range");
    const double bearing = core::wrapAngle(in_.number(4, "bearing"));
    const double sr = sigmaField(5, "sr"), sb = sigmaField(6, "sb");
    obs.z.resize(2);
    obs.z << range, bearing;
    obs.R = Eigen::Vector2d(sr * sr, sb * sb).asDiagonal();
    obs.line = in_.lineNumber();
    rec_.steps.back().observations.push_back(std::move(obs));
  }

  // KNOWN id x y s
  void onKnown() {
    in_.expectFields(5, "KNOWN id x y s");
    const int id = idField(1);
    const auto [it, inserted] = known_lines_.emplace(id, in_.lineNumber());
    if (!inserted)
      in_.fail("duplicate KNOWN id " + std::to_string(id) + " (first on line " +
               std::to_string(it->second) + "; expected each id once)");
    core::KnownLandmark known;
    known.p = Eigen::Vector2d(in_.coordinate(2, "x"), in_.coordinate(3, "y"));
    known.sigma = sigmaField(4, "s");
    rec_.known[id] = known;
  }

  // TRUTH t x y phi: the true pose of the most recent ODOM line.
  void onTruth() {
    in_.expectFields(5, "TRUTH t x y phi");
    if (rec_.steps.empty())
      in_.fail("TRUTH before the first ODOM (expected each TRUTH after its ODOM line)");
    const double t = timeField(1);
    if (t != rec_.steps.back().t)
      in_.fail("TRUTH time " + str(in_.token(1)) + " differs from the most recent ODOM time " +
               numberText(rec_.steps.back().t) + " (line " + std::to_string(odom_lines_.back()) +
               "; expected equal)");
    if (truth_lines_.back() != 0)
      in_.fail("second TRUTH for the ODOM on line " + std::to_string(odom_lines_.back()) +
               " (expected one TRUTH per ODOM; the first is on line " +
               std::to_string(truth_lines_.back()) + ")");
    truth_.back() = core::Pose2(in_.coordinate(2, "x"), in_.coordinate(3, "y"),
                                core::wrapAngle(in_.number(4, "phi")));
    truth_lines_.back() = in_.lineNumber();
    ++truth_count_;
  }

  // TRUTH_CORNER id x y
  void onTruthCorner() {
    in_.expectFields(4, "TRUTH_CORNER id x y");
    const int id = idField(1);
    const auto [it, inserted] = truth_corner_lines_.emplace(id, in_.lineNumber());
    if (!inserted)
      in_.fail("duplicate TRUTH_CORNER id " + std::to_string(id) + " (first on line " +
               std::to_string(it->second) + "; expected each id once)");
    rec_.truth_landmarks[id] = Eigen::Vector2d(in_.coordinate(2, "x"), in_.coordinate(3, "y"));
  }

  void finish() {
    if (rec_.steps.empty())
      in_.failAtEnd("end of file without any ODOM record (expected at least one pose)");
    if (truth_count_ == 0) return;
    for (std::size_t k = 0; k < rec_.steps.size(); ++k)
      if (truth_lines_[k] == 0)
        throw core::InputError(
            in_.path(), odom_lines_[k],
            "this ODOM has no TRUTH line, but " + std::to_string(truth_count_) + " of the " +
                std::to_string(rec_.steps.size()) +
                " ODOM lines have one (expected one TRUTH after every ODOM, or none)");
    rec_.truth = std::move(truth_);
  }

  LineReader in_;
  core::Recording rec_;
  int start_line_ = 0;  // 0 until START is read
  double start_time_ = 0.0;
  bool have_time_ = false;
  double last_time_ = 0.0;
  int last_time_line_ = 0;
  std::vector<int> odom_lines_;   // source line of each step
  std::vector<int> truth_lines_;  // source line of each step's TRUTH, 0 if none yet
  std::vector<core::Pose2> truth_;
  int truth_count_ = 0;
  std::map<int, int> known_lines_, truth_corner_lines_;
};

// ---- writer -------------------------------------------------------------------------------

[[noreturn]] void notWritable(const std::string& what) {
  throw std::invalid_argument("writeCornerLog: " + what);
}

/// The standard deviations of a diagonal covariance with positive diagonal.
template <typename Matrix>
std::vector<double> diagonalSigmas(const Matrix& cov, int n, const std::string& what) {
  if (cov.rows() != n || cov.cols() != n)
    notWritable(what + " must be " + std::to_string(n) + "x" + std::to_string(n));
  std::vector<double> sigmas;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      if (i != j && cov(i, j) != 0.0) notWritable(what + " must be diagonal");
    if (!(cov(i, i) >= DBL_MIN) || !std::isfinite(cov(i, i)))  // the loader's sigma range
      notWritable(what + " must have a positive, finite, normal diagonal");
    sigmas.push_back(std::sqrt(cov(i, i)));  // sqrt(fl(s*s)) == s: reloads bit-identically
  }
  return sigmas;
}

void appendLine(std::string* out, const char* record, std::initializer_list<double> fields) {
  out->append(record);
  for (double x : fields) {
    out->push_back(' ');
    appendNumber(out, x);
  }
  out->push_back('\n');
}

}  // namespace

core::Recording loadCornerLog(const std::string& path) { return CornerLogParser(path).parse(); }

/// Refuses a value the loader's range check would reject (docs/reliability.md, value ranges),
/// so that everything the writer writes reloads.
void checkWritableRange(double v, double lo, double hi, const char* what) {
  if (!(v >= lo && v <= hi)) notWritable(std::string(what) + " outside the loader's value range");
}

std::string cornerLogText(const core::Recording& rec) {
  if (!rec.motion || rec.motion->name() != "unicycle")
    notWritable("the motion model must be the unicycle model");
  if (!rec.measurement || rec.measurement->name() != "range-bearing")
    notWritable("the measurement model must be range-bearing");
  if (rec.steps.empty()) notWritable("the recording has no steps");
  if (!rec.truth.empty() && rec.truth.size() != rec.steps.size())
    notWritable("truth must have one pose per step or none");

  std::string out;
  out.reserve(rec.steps.size() * 160 + rec.measurementCount() * 64 + 256);
  out.append(kCornerLogFormatLine).append("\n");
  std::string source = rec.source;
  for (char& c : source)
    if (c == '\n' || c == '\r') c = ' ';
  if (!source.empty()) out.append("# source: ").append(source).append("\n");

  const std::vector<double> s0 = diagonalSigmas(rec.start_cov, 3, "start_cov");
  for (int i = 0; i < 2; ++i)
    checkWritableRange(rec.start(i), -kMaxCoordinate, kMaxCoordinate, "a START coordinate");
  appendLine(&out, "START",
             {rec.steps[0].t, rec.start.x(), rec.start.y(), rec.start.z(), s0[0], s0[1], s0[2]});
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    if (k > 0 && !(step.t > rec.steps[k - 1].t)) notWritable("step times must increase");
    if (step.control.size() != 2) notWritable("controls must be (v, w)");
    checkWritableRange(step.t, -kMaxTime, kMaxTime, "a step time");
    checkWritableRange(step.control(0), -kMaxRate, kMaxRate, "a speed");
    checkWritableRange(step.control(1), -kMaxRate, kMaxRate, "a turn rate");
    const std::vector<double> so = diagonalSigmas(step.Q, 2, "Q");
    appendLine(&out, "ODOM", {step.t, step.control(0), step.control(1), so[0], so[1]});
    if (!rec.truth.empty()) {
      const core::Pose2& x = rec.truth[k];
      checkWritableRange(x.x(), -kMaxCoordinate, kMaxCoordinate, "a TRUTH coordinate");
      checkWritableRange(x.y(), -kMaxCoordinate, kMaxCoordinate, "a TRUTH coordinate");
      appendLine(&out, "TRUTH", {step.t, x.x(), x.y(), x.z()});
    }
    for (const core::Observation& obs : step.observations) {
      if (obs.landmark_id < 0) notWritable("every observation needs a landmark id >= 0");
      if (obs.z.size() != 2 || !(obs.z(0) > 0.0))
        notWritable("observations must be (range > 0, bearing)");
      checkWritableRange(obs.z(0), kMinRange, kMaxCoordinate, "a range");
      const std::vector<double> sz = diagonalSigmas(obs.R, 2, "R");
      out.append("CORNER ");
      appendNumber(&out, step.t);
      out.append(" ").append(std::to_string(obs.landmark_id));
      for (double x : {obs.z(0), obs.z(1), sz[0], sz[1]}) {
        out.push_back(' ');
        appendNumber(&out, x);
      }
      out.push_back('\n');
    }
  }
  for (const auto& [id, known] : rec.known) {
    if (id < 0 || !(known.sigma > 0.0)) notWritable("KNOWN needs id >= 0 and sigma > 0");
    for (int i = 0; i < 2; ++i)
      checkWritableRange(known.p(i), -kMaxCoordinate, kMaxCoordinate, "a KNOWN coordinate");
    out.append("KNOWN ").append(std::to_string(id));
    for (double x : {known.p.x(), known.p.y(), known.sigma}) {
      out.push_back(' ');
      appendNumber(&out, x);
    }
    out.push_back('\n');
  }
  for (const auto& [id, p] : rec.truth_landmarks) {
    if (id < 0) notWritable("TRUTH_CORNER needs id >= 0");
    for (int i = 0; i < 2; ++i)
      checkWritableRange(p(i), -kMaxCoordinate, kMaxCoordinate, "a TRUTH_CORNER coordinate");
    out.append("TRUTH_CORNER ").append(std::to_string(id));
    for (double x : {p.x(), p.y()}) {
      out.push_back(' ');
      appendNumber(&out, x);
    }
    out.push_back('\n');
  }
  return out;
}

void writeCornerLog(const core::Recording& rec, const std::string& path) {
  const std::string text = cornerLogText(rec);
  AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace ocslam::io
