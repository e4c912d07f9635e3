#include "ocslam/io/mrclam.h"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/core/se2.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"

namespace ocslam::io {

namespace {

constexpr int kRobotCount = 5;  // subjects 1..5 are the robots, larger subjects are landmarks

struct OdometryRow {
  double t = 0.0, v = 0.0, w = 0.0;
};

struct Sighting {
  double t = 0.0;
  int subject = 0;
  double range = 0.0, bearing = 0.0;
  int line = 0;
};

struct ViconRow {
  double t = 0.0;
  core::Pose2 pose = core::Pose2::Zero();
  int line = 0;
};

std::map<int, int> readBarcodes(const std::string& path) {
  LineReader in(path);
  std::map<int, int> subject_of;  // barcode -> subject
  std::map<int, int> seen_subjects;
  while (in.next()) {
    in.expectFields(2, "Barcodes.dat row (subject barcode)");
    const int subject = static_cast<int>(in.integer(0, "subject", 1, 100000));
    const int barcode = static_cast<int>(in.integer(1, "barcode", 0, INT_MAX));
    if (subject_of.count(barcode)) in.fail("barcode " + std::to_string(barcode) + " listed twice");
    if (seen_subjects.count(subject))
      in.fail("subject " + std::to_string(subject) + " listed twice");
    subject_of[barcode] = subject;
    seen_subjects[subject] = barcode;
  }
  if (subject_of.empty()) in.failNoRows("'subject barcode' rows");
  return subject_of;
}

std::map<int, Eigen::Vector2d> readLandmarkTruth(const std::string& path,
                                                 std::map<int, double>* sigma = nullptr) {
  LineReader in(path);
  std::map<int, Eigen::Vector2d> landmarks;
  while (in.next()) {
    in.expectFields(5, "Landmark_Groundtruth.dat row (subject x y sd_x sd_y)");
    const int subject = static_cast<int>(in.integer(0, "subject", 1, 100000));
    if (subject <= kRobotCount)
      in.fail("subject " + std::to_string(subject) + " is a robot (1-5), not a landmark");
    const Eigen::Vector2d p(in.coordinate(1, "x"), in.coordinate(2, "y"));
    const double sx = in.nonNegative(3, "sd_x"), sy = in.nonNegative(4, "sd_y");
    if (!landmarks.emplace(subject, p).second)
      in.fail("landmark " + std::to_string(subject) + " listed twice");
    if (sigma) (*sigma)[subject] = std::max({sx, sy, kMinKnownSigma});
  }
  if (landmarks.empty()) in.failNoRows("landmark rows");
  return landmarks;
}

/// Odometry rows in strictly increasing time; a row repeating the previous time replaces it.
std::vector<OdometryRow> readOdometry(const std::string& path, MrclamReport* report) {
  LineReader in(path);
  std::vector<OdometryRow> rows;
  while (in.next()) {
    in.expectFields(3, "odometry row (time v w)");
    OdometryRow row{in.time(0, "time"), in.rate(1, "v"), in.rate(2, "w")};
    const bool repeat = in.checkTimeOrder(row.t, LineReader::TimeOrder::kNonDecreasing);
    ++report->odometry_rows;
    if (repeat) {
      rows.back() = row;
      ++report->odometry_rows_merged;
    } else {
      rows.push_back(row);
    }
  }
  if (rows.empty()) in.failNoRows("odometry rows (time v w)");
  return rows;
}

/// Landmark sightings in time order; robots and unknown barcodes are dropped and counted.
std::vector<Sighting> readSightings(const std::string& path, const std::map<int, int>& subject_of,
                                    MrclamReport* report) {
  LineReader in(path);
  std::vector<Sighting> rows;
  while (in.next()) {
    in.expectFields(4, "measurement row (time barcode range bearing)");
    Sighting s;
    s.t = in.time(0, "time");
    const int barcode = static_cast<int>(in.integer(1, "barcode", 0, INT_MAX));
    s.range = in.range(2, "range");
    s.bearing = in.number(3, "bearing");
    if (std::abs(s.bearing) > core::kPi) in.fail("bearing must be within [-pi, pi]");
    s.line = in.lineNumber();
    in.checkTimeOrder(s.t, LineReader::TimeOrder::kNonDecreasing);
    ++report->measurement_rows;

    const auto it = subject_of.find(barcode);
    if (it == subject_of.end()) {
      ++report->unknown_barcodes_dropped;
      continue;
    }
    if (it->second <= kRobotCount) {
      ++report->robot_sightings_dropped;
      continue;
    }
    s.subject = it->second;
    rows.push_back(s);
  }
  if (report->measurement_rows == 0) in.failNoRows("measurement rows (time barcode range bearing)");
  return rows;
}

std::vector<ViconRow> readVicon(const std::string& path) {
  LineReader in(path);
  std::vector<ViconRow> rows;
  while (in.next()) {
    in.expectFields(4, "ground-truth row (time x y theta)");
    ViconRow row;
    row.t = in.time(0, "time");
    row.pose << in.coordinate(1, "x"), in.coordinate(2, "y"), in.number(3, "theta");
    row.line = in.lineNumber();
    in.checkTimeOrder(row.t, LineReader::TimeOrder::kNonDecreasing);
    rows.push_back(row);
  }
  if (rows.empty()) in.failNoRows("ground-truth rows (time x y theta)");
  return rows;
}

/// Linear interpolation of the Vicon track at increasing query times (heading on the circle).
class ViconInterpolator {
 public:
  explicit ViconInterpolator(const std::vector<ViconRow>& rows) : rows_(rows) {}

  /// Pose at time t; times outside the track are held at its end samples (`clamped` is set).
  /// `line` is set to the row the pose comes from (the later row of an interpolation).
  core::Pose2 at(double t, bool* clamped, int* line) {
    *line = rows_.front().line;
    *clamped = t < rows_.front().t || t > rows_.back().t;
    if (t <= rows_.front().t) return rows_.front().pose;
    *line = rows_.back().line;
    if (t >= rows_.back().t) return rows_.back().pose;
    while (cursor_ + 1 < rows_.size() && rows_[cursor_ + 1].t < t) ++cursor_;
    const ViconRow& a = rows_[cursor_];
    const ViconRow& b = rows_[cursor_ + 1];
    *line = b.line;
    const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
    core::Pose2 p;
    p.head<2>() = a.pose.head<2>() + s * (b.pose.head<2>() - a.pose.head<2>());
    p(2) = core::wrapAngle(a.pose(2) + s * core::wrapAngle(b.pose(2) - a.pose(2)));
    return p;
  }

 private:
  const std::vector<ViconRow>& rows_;
  std::size_t cursor_ = 0;
};

void checkOptions(const std::string& dir, const MrclamOptions& o) {
  auto bad = [&](const std::string& what) {
    throw core::InputError(dir, 0, "invalid option: " + what);
  };
  if (o.robot < 1 || o.robot > kRobotCount) bad("robot must be 1..5");
  if (o.max_poses == 0 || o.max_poses < -1) bad("max_poses must be positive or -1 (all)");
  if (!(o.max_pose_gap >= 0.0)) bad("max_pose_gap must be >= 0");
  if (!(o.velocity_noise_density > 0.0) || !(o.turn_rate_noise_density > 0.0))
    bad("odometry noise densities must be positive");
  if (!(o.sigma_range > 0.0) || !(o.sigma_bearing > 0.0))
    bad("measurement sigmas must be positive");
  if (!(o.start_sigma_xy > 0.0) || !(o.start_sigma_phi > 0.0) || !(o.resected_sigma_xy > 0.0) ||
      !(o.resected_sigma_phi > 0.0))
    bad("start sigmas must be positive");
}

/// Appends steps in time order, splitting long intervals and honouring max_poses.
class StepSequence {
 public:
  StepSequence(std::vector<core::Step>* steps, const MrclamOptions& options, MrclamReport* report,
               std::string odometry_path)
      : steps_(steps), options_(options), report_(report), path_(std::move(odometry_path)) {}

  bool full() const {
    return options_.max_poses > 0 && static_cast<int>(steps_->size()) >= options_.max_poses;
  }

  /// Adds a pose at time t whose control is o; false if the pose limit came first.
  bool add(double t, const ControlVec& o) {
    if (!steps_->empty() && options_.max_pose_gap > 0.0) {
      const core::Step previous = steps_->back();
      const double gap = t - previous.t;
      const double needed = std::ceil(gap / options_.max_pose_gap - 1e-9);
      if (!(needed <= kMaxPiecesPerGap))  // also a gap that overflows to infinity
        throw core::InputError(
            path_, 0,
            "the poses at t = " + std::to_string(previous.t) + " and " + std::to_string(t) +
                " are too far apart for max_pose_gap = " + std::to_string(options_.max_pose_gap) +
                " (expected at most " + std::to_string(static_cast<long>(kMaxPiecesPerGap)) +
                " sub-steps per interval)");
      const int pieces = static_cast<int>(needed);
      for (int k = 1; k < pieces; ++k) {
        if (full()) return false;
        core::Step split;
        split.t = previous.t + gap * k / pieces;
        split.control = previous.control;
        steps_->push_back(split);
        ++report_->gap_poses_inserted;
      }
    }
    if (full()) return false;
    core::Step step;
    step.t = t;
    step.control = o;
    steps_->push_back(step);
    return true;
  }

 private:
  static constexpr double kMaxPiecesPerGap = 1e6;
  std::vector<core::Step>* steps_;
  const MrclamOptions& options_;
  MrclamReport* report_;
  std::string path_;
};

/// The observation of one sighting, with noise R.
core::Observation observationOf(const Sighting& s, const MeasCov& R) {
  core::Observation obs;
  obs.landmark_id = s.subject;
  obs.z = MeasVec(2);
  obs.z << s.range, s.bearing;
  obs.R = R;
  obs.line = s.line;
  return obs;
}

/// Merges the odometry rows and the sighting times into one time-ordered pose sequence: a pose at
/// every row time and one at every sighting time between rows (holding the row's v, w), every
/// sighting attached to the pose of its time. Sightings outside the odometry's time span are
/// dropped and counted.
std::vector<core::Step> buildSteps(const std::vector<OdometryRow>& odometry,
                                   const std::vector<Sighting>& sightings,
                                   const MrclamOptions& options, const std::string& odometry_path,
                                   MrclamReport* report) {
  const double t_first = odometry.front().t, t_last = odometry.back().t;
  std::size_t m = 0;
  while (m < sightings.size() && sightings[m].t < t_first) ++m;
  report->outside_odometry_dropped = static_cast<int>(m);
  for (const Sighting& s : sightings)
    if (s.t > t_last) ++report->outside_odometry_dropped;

  MeasCov R(2, 2);
  R << options.sigma_range * options.sigma_range, 0, 0,
      options.sigma_bearing * options.sigma_bearing;
  std::vector<core::Step> steps;
  StepSequence sequence(&steps, options, report, odometry_path);
  ControlVec held(2);
  std::size_t i = 0;
  while (true) {
    const bool have_odometry = i < odometry.size();
    const bool have_sighting = m < sightings.size() && sightings[m].t <= t_last;
    if (!have_odometry && !have_sighting) break;
    double t;
    bool inserted = false;
    if (have_odometry && (!have_sighting || odometry[i].t <= sightings[m].t)) {
      t = odometry[i].t;
      held << odometry[i].v, odometry[i].w;
      ++i;
    } else {
      t = sightings[m].t;  // between rows: a pose of its own, holding the current row's v, w
      inserted = true;
    }
    if (!sequence.add(t, held)) break;
    if (inserted) ++report->measurement_poses_inserted;
    for (; m < sightings.size() && sightings[m].t == t; ++m)
      steps.back().observations.push_back(observationOf(sightings[m], R));
    if (sequence.full()) break;
  }
  return steps;
}

/// Odometry noise: white noise of density q over each step's interval dt, Q = q / dt.
void setOdometryNoise(const MrclamOptions& options, const std::string& odometry_path,
                      std::vector<core::Step>* steps) {
  for (std::size_t k = 0; k < steps->size(); ++k) {
    core::Step& step = (*steps)[k];
    double dt = 1.0;
    if (k + 1 < steps->size())
      dt = (*steps)[k + 1].t - step.t;
    else if (k > 0)
      dt = step.t - (*steps)[k - 1].t;  // the last control is never applied
    step.Q = ControlCov::Zero(2, 2);
    step.Q(0, 0) = options.velocity_noise_density / dt;
    step.Q(1, 1) = options.turn_rate_noise_density / dt;
    // Hostile times (1e-308 apart, or 1e308 apart) would give an infinite or zero noise.
    const double lo = std::min(step.Q(0, 0), step.Q(1, 1)),
                 hi = std::max(step.Q(0, 0), step.Q(1, 1));
    if (!std::isfinite(dt) || !(lo >= DBL_MIN) || !std::isfinite(hi))
      throw core::InputError(
          odometry_path, 0,
          "the poses at t = " + std::to_string(step.t) + " are " + std::to_string(dt) +
              " s from the next: the odometry noise q/dt is out of range (expected "
              "pose times a representable, non-vanishing interval apart)");
  }
}

/// The Vicon track of `truth_path` interpolated at every step time into rec->truth; START is its
/// pose at the first step.
void attachTruth(const std::string& truth_path, core::Recording* rec, MrclamReport* report) {
  const std::vector<ViconRow> vicon = readVicon(truth_path);
  report->has_truth = true;
  report->truth_rows = static_cast<int>(vicon.size());
  ViconInterpolator track(vicon);
  rec->truth.reserve(rec->steps.size());
  for (const core::Step& step : rec->steps) {
    bool clamped = false;
    int line = 0;
    rec->truth.push_back(track.at(step.t, &clamped, &line));
    if (!rec->truth.back().allFinite())  // interpolating between huge coordinates overflows
      throw core::InputError(truth_path, line,
                             "interpolating the ground truth at t = " + std::to_string(step.t) +
                                 " overflows (expected coordinates of a plausible size)");
    if (clamped) ++report->truth_steps_clamped;
  }
  rec->start = rec->truth.front();  // the Vicon pose at the first odometry time
}

}  // namespace

StartResection resectStart(const core::Recording& rec, double min_window_s) {
  const std::string where = rec.source.empty() ? std::string("recording") : rec.source;
  if (!rec.motion || !rec.measurement || !rec.measurement->invertible())
    throw core::InputError(where, 0,
                           "resecting START needs a motion model and an invertible measurement "
                           "model");
  StartResection fit;
  // Each sighting in pose 0's frame (frame 0) and in the survey frame.
  std::vector<Eigen::Vector2d> in_pose0, in_survey;
  core::Pose2 x = core::Pose2::Zero();  // pose k dead-reckoned in frame 0: T_0_k
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    if (k > 0)
      x = rec.motion->propagate(x, rec.steps[k - 1].control, rec.steps[k].t - rec.steps[k - 1].t);
    for (const core::Observation& o : rec.steps[k].observations) {
      const auto known = rec.known.find(o.landmark_id);
      if (known == rec.known.end()) continue;
      const Eigen::Vector2d r = rec.measurement->toRelative(o.z);  // in the robot frame k
      in_pose0.push_back(core::Se2d::fromPose(x) * r);
      in_survey.push_back(known->second.p);
      if (std::find(fit.subjects.begin(), fit.subjects.end(), o.landmark_id) == fit.subjects.end())
        fit.subjects.push_back(o.landmark_id);
      fit.window_s = rec.steps[k].t - rec.steps.front().t;
    }
    // The whole step is in: the first with a second landmark, at or after min_window_s.
    if (fit.subjects.size() >= 2 && rec.steps[k].t - rec.steps.front().t >= min_window_s) break;
  }
  if (fit.subjects.size() < 2)
    throw KnownSubjectsError(where, 0,
                             "resecting START needs sightings of two distinct KNOWN landmarks (" +
                                 std::to_string(fit.subjects.size()) + " seen)");
  // Pose 0 in the survey frame, T_survey_0, is the rigid fit of frame 0's points onto the
  // survey's (core::fitSe2, the closed-form 2-D Procrustes). The two distinct KNOWN subjects
  // give two distinct survey points, so the fit is defined unless every sighting in frame 0
  // falls on one point, which no real recording does.
  const core::Se2d T_survey_0 = core::fitSe2(in_pose0, in_survey);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < in_pose0.size(); ++i)
    sum_sq += (T_survey_0 * in_pose0[i] - in_survey[i]).squaredNorm();
  fit.sightings = static_cast<int>(in_pose0.size());
  fit.rms_m = std::sqrt(sum_sq / static_cast<double>(in_pose0.size()));
  fit.start = T_survey_0.toPose();
  fit.start(2) = core::wrapAngle(fit.start(2));
  return fit;
}

core::Recording loadMrclam(const std::string& dir, const MrclamOptions& options,
                           MrclamReport* report_out) {
  checkOptions(dir, options);
  MrclamReport report;
  const std::string robot = "Robot" + std::to_string(options.robot);

  core::Recording rec;
  rec.source = dir + "/" + robot;
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();

  const std::map<int, int> subject_of = readBarcodes(dir + "/Barcodes.dat");
  std::map<int, double> survey_sigma;
  rec.truth_landmarks = readLandmarkTruth(dir + "/Landmark_Groundtruth.dat", &survey_sigma);
  for (int subject : options.known_subjects) {
    const auto it = rec.truth_landmarks.find(subject);
    if (it == rec.truth_landmarks.end())
      throw KnownSubjectsError(dir + "/Landmark_Groundtruth.dat", 0,
                               "expected landmark subject " + std::to_string(subject) +
                                   " in the survey, as a KNOWN landmark");
    rec.known[subject] = core::KnownLandmark{it->second, survey_sigma[subject]};
  }
  const std::string odometry_path = dir + "/" + robot + "_Odometry.dat";
  std::vector<OdometryRow> odometry = readOdometry(odometry_path, &report);
  for (OdometryRow& row : odometry) {
    row.v *= options.v_scale;
    row.w *= options.w_scale;
  }
  const std::vector<Sighting> sightings =
      readSightings(dir + "/" + robot + "_Measurement.dat", subject_of, &report);

  rec.steps = buildSteps(odometry, sightings, options, odometry_path, &report);
  setOdometryNoise(options, odometry_path, &rec.steps);
  report.landmark_sightings = static_cast<int>(rec.measurementCount());

  const std::string truth_path = dir + "/" + robot + "_Groundtruth.dat";
  const bool has_truth_file = std::filesystem::exists(truth_path);
  if (has_truth_file) attachTruth(truth_path, &rec, &report);  // sets START to the Vicon pose
  using Start = MrclamOptions::Start;
  Start start = options.start;
  if (start == Start::kAuto)
    start = has_truth_file       ? Start::kVicon
            : !rec.known.empty() ? Start::kResection
                                 : Start::kOrigin;
  if (start == Start::kVicon && !has_truth_file)
    throw core::InputError(truth_path, 0, "START from Vicon needs this file");
  double sigma_xy = options.start_sigma_xy, sigma_phi = options.start_sigma_phi;
  report.start = "vicon";
  if (start == Start::kOrigin) {
    rec.start = core::Pose2::Zero();
    report.start = "origin";
  } else if (start == Start::kResection) {
    report.resection = resectStart(rec, options.resection_window_s);
    rec.start = report.resection.start;
    report.start = "resection";
    sigma_xy = options.resected_sigma_xy;
    sigma_phi = options.resected_sigma_phi;
  }
  rec.start_cov =
      Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_phi * sigma_phi).asDiagonal();
  if (report_out) *report_out = report;
  return rec;
}

}  // namespace ocslam::io

namespace ocslam::io {

namespace {

/// One window of an odometry fit: the commanded v and w integrated over it, the Vicon forward
/// displacement (along the mid-window heading) and wrapped heading change, and the largest
/// spacing of the Vicon samples that cover it.
struct OdometryWindow {
  double iv = 0.0, iw = 0.0, forward = 0.0, turned = 0.0, vicon_gap = 0.0;
};

/// Largest spacing of consecutive Vicon rows over [a, b] (the rows bracketing a and b
/// included); `cursor` only moves forward, so a and b must not decrease between calls.
double viconGap(const std::vector<ViconRow>& rows, std::size_t* cursor, double a, double b) {
  while (*cursor + 1 < rows.size() && rows[*cursor + 1].t <= a) ++*cursor;
  double gap = 0.0;
  for (std::size_t j = *cursor; j + 1 < rows.size() && rows[j].t < b; ++j)
    gap = std::max(gap, rows[j + 1].t - rows[j].t);
  return gap;
}

/// Consecutive windows of `window_s` over the time both the odometry and the Vicon track cover
/// (windows with a non-finite Vicon motion are left out).
std::vector<OdometryWindow> odometryWindows(const std::vector<OdometryRow>& odo,
                                            const std::vector<ViconRow>& vicon, double window_s) {
  std::vector<OdometryWindow> out;
  if (odo.size() < 2 || vicon.size() < 2) return out;
  ViconInterpolator track(vicon);
  const double t0 = std::max(odo.front().t, vicon.front().t);
  const double t1 = std::min(odo.back().t, vicon.back().t);
  std::size_t i = 0;       // the odometry row in force at the window's start
  std::size_t gap_at = 0;  // viconGap's cursor
  for (double a = t0; a + window_s <= t1; a += window_s) {
    const double b = a + window_s;
    OdometryWindow w;
    // Commanded v and w integrated over [a, b]: each row holds until the next one.
    while (i + 1 < odo.size() && odo[i + 1].t <= a) ++i;
    for (std::size_t j = i; j < odo.size() && odo[j].t < b; ++j) {
      const double s = std::max(a, odo[j].t);
      const double e = j + 1 < odo.size() ? std::min(b, odo[j + 1].t) : b;
      if (e > s) {
        w.iv += odo[j].v * (e - s);
        w.iw += odo[j].w * (e - s);
      }
    }
    bool clamped = false;
    int line = 0;
    const core::Pose2 pa = track.at(a, &clamped, &line), pb = track.at(b, &clamped, &line);
    const double mid = pa(2) + 0.5 * core::wrapAngle(pb(2) - pa(2));
    w.forward = (pb - pa).head<2>().dot(Eigen::Vector2d(std::cos(mid), std::sin(mid)));
    w.turned = core::wrapAngle(pb(2) - pa(2));
    w.vicon_gap = viconGap(vicon, &gap_at, a, b);
    if (!std::isfinite(w.forward) || !std::isfinite(w.turned)) continue;
    out.push_back(w);
  }
  return out;
}

/// The robots other than `excluded` whose ground-truth file exists.
std::vector<int> robotsWithTruth(const std::string& dir, int excluded) {
  std::vector<int> out;
  for (int r = 1; r <= kRobotCount; ++r)
    if (r != excluded &&
        std::filesystem::exists(dir + "/Robot" + std::to_string(r) + "_Groundtruth.dat"))
      out.push_back(r);
  return out;
}

double median(std::vector<double> x) {
  const std::size_t n = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n), x.end());
  const double upper = x[n];
  if (x.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n)));
}

double rms(const std::vector<double>& r) {
  double sum_sq = 0.0;
  for (double x : r) sum_sq += x * x;
  return std::sqrt(sum_sq / static_cast<double>(r.size()));
}

/// RMS (about 0) of the residuals within kNoiseOutlierSigmas robust sigmas of their median;
/// `rejected` counts the others. Nothing is rejected when the MAD is 0.
double robustRms(const std::vector<double>& r, int* rejected) {
  *rejected = 0;
  const double m = median(r);
  std::vector<double> dev(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) dev[i] = std::abs(r[i] - m);
  const double bound = kNoiseOutlierSigmas * 1.4826 * median(dev);
  double sum_sq = 0.0;
  int kept = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (bound > 0.0 && dev[i] > bound) {
      ++*rejected;
      continue;
    }
    sum_sq += r[i] * r[i];
    ++kept;
  }
  return std::sqrt(sum_sq / kept);
}

}  // namespace

OdometryScale fitOdometryScale(const std::string& dir, int excluded_robot) {
  OdometryScale fit;
  double cv = 0, mv = 0, cw = 0, mw = 0;  // sum c m and sum c^2 of v and of w
  for (int r : robotsWithTruth(dir, excluded_robot)) {
    const std::string robot = dir + "/Robot" + std::to_string(r);
    if (!std::filesystem::exists(robot + "_Odometry.dat")) continue;
    MrclamReport unused;
    const std::vector<OdometryWindow> windows = odometryWindows(
        readOdometry(robot + "_Odometry.dat", &unused), readVicon(robot + "_Groundtruth.dat"), 1.0);
    for (const OdometryWindow& w : windows) {
      cv += w.iv * w.forward;
      mv += w.iv * w.iv;
      cw += w.iw * w.turned;
      mw += w.iw * w.iw;
    }
    if (!windows.empty()) {
      fit.robots.push_back(r);
      fit.windows += static_cast<int>(windows.size());
    }
  }
  if (fit.robots.empty() || mv <= 0 || mw <= 0)
    throw core::InputError(dir, 0,
                           "expected another robot with Robot<N>_Groundtruth.dat and odometry to "
                           "fit the odometry scale on");
  fit.v_scale = cv / mv;
  fit.w_scale = cw / mw;
  return fit;
}

MrclamNoise fitMrclamNoise(const std::string& dir, int excluded_robot, const OdometryScale& scale) {
  MrclamNoise fit;
  fit.window_s = 1.0;
  const std::vector<int> candidates = robotsWithTruth(dir, excluded_robot);
  std::vector<double> rv, rw, rr, rb;  // residuals of v, w (per window), range, bearing
  if (!candidates.empty()) {
    const std::map<int, int> subject_of = readBarcodes(dir + "/Barcodes.dat");
    const std::map<int, Eigen::Vector2d> landmarks =
        readLandmarkTruth(dir + "/Landmark_Groundtruth.dat");
    for (int r : candidates) {
      const std::string robot = dir + "/Robot" + std::to_string(r);
      const std::vector<ViconRow> vicon = readVicon(robot + "_Groundtruth.dat");
      bool used = false;
      if (std::filesystem::exists(robot + "_Odometry.dat")) {
        MrclamReport unused;
        for (const OdometryWindow& w :
             odometryWindows(readOdometry(robot + "_Odometry.dat", &unused), vicon, fit.window_s)) {
          if (w.vicon_gap > kMaxViconGap) {
            ++fit.windows_vicon_gap;
            continue;
          }
          rv.push_back(w.forward - scale.v_scale * w.iv);
          rw.push_back(core::wrapAngle(w.turned - scale.w_scale * w.iw));
          ++fit.windows;
          used = true;
        }
      }
      if (std::filesystem::exists(robot + "_Measurement.dat")) {
        MrclamReport unused;
        ViconInterpolator track(vicon);
        std::size_t gap_at = 0;
        for (const Sighting& s : readSightings(robot + "_Measurement.dat", subject_of, &unused)) {
          const auto lm = landmarks.find(s.subject);
          if (lm == landmarks.end()) continue;  // a barcode of a landmark the survey lacks
          bool clamped = false;
          int line = 0;
          const core::Pose2 x = track.at(s.t, &clamped, &line);
          if (clamped || viconGap(vicon, &gap_at, s.t, s.t) > kMaxViconGap) {
            ++fit.measurements_vicon_gap;
            continue;
          }
          const Eigen::Vector2d d = lm->second - x.head<2>();
          rr.push_back(s.range - d.norm());
          rb.push_back(core::wrapAngle(s.bearing - std::atan2(d.y(), d.x()) + x(2)));
          ++fit.measurements;
          used = true;
        }
      }
      if (used) fit.robots.push_back(r);
    }
  }
  if (rv.empty() || rr.empty())
    throw core::InputError(dir, 0,
                           "expected another robot with Robot<N>_Groundtruth.dat, odometry and "
                           "landmark sightings to fit the noise on");
  const double qv = robustRms(rv, &fit.velocity_windows_rejected);
  const double qw = robustRms(rw, &fit.turn_rate_windows_rejected);
  fit.velocity_noise_density = qv * qv / fit.window_s;
  fit.turn_rate_noise_density = qw * qw / fit.window_s;
  fit.sigma_range = robustRms(rr, &fit.range_rejected);
  fit.sigma_bearing = robustRms(rb, &fit.bearing_rejected);
  fit.velocity_noise_density_untrimmed = rms(rv) * rms(rv) / fit.window_s;
  fit.turn_rate_noise_density_untrimmed = rms(rw) * rms(rw) / fit.window_s;
  fit.sigma_range_untrimmed = rms(rr);
  fit.sigma_bearing_untrimmed = rms(rb);
  return fit;
}

}  // namespace ocslam::io
