#include "ocslam/io/victoria_park_raw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "ocslam/core/input_error.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"

namespace ocslam::io {

std::size_t VictoriaRawData::detectionCount() const {
  std::size_t n = 0;
  for (const VictoriaLaserScan& s : scans) n += s.detections.size();
  return n;
}

namespace {

constexpr int kMaxDetectionsPerScan = 10000;

std::vector<VictoriaOdometrySample> readOdometry(const std::string& path) {
  LineReader in(path);
  std::vector<VictoriaOdometrySample> rows;
  while (in.next()) {
    in.expectFields(3, "odometry row (time speed steering)");
    VictoriaOdometrySample s{in.time(0, "time"), in.rate(1, "speed"), in.number(2, "steering")};
    if (!(std::abs(s.steering) < core::kPi / 2)) in.fail("steering must be within (-pi/2, pi/2)");
    in.checkTimeOrder(s.t, LineReader::TimeOrder::kIncreasing);
    rows.push_back(s);
  }
  if (rows.empty()) in.failNoRows("odometry rows (time speed steering)");
  return rows;
}

std::vector<VictoriaLaserScan> readScans(const std::string& path, int max_scans) {
  LineReader in(path);
  std::vector<VictoriaLaserScan> scans;
  while ((max_scans < 0 || static_cast<int>(scans.size()) < max_scans) && in.next()) {
    in.expectAtLeast(2, "laser row (time n r1 a1 d1 ... rn an dn)");
    VictoriaLaserScan scan;
    scan.t = in.time(0, "time");
    scan.line = in.lineNumber();
    const int n = static_cast<int>(in.integer(1, "n", 0, kMaxDetectionsPerScan));
    in.expectFields(2 + 3 * static_cast<std::size_t>(n),
                    "laser row with n = " + std::to_string(n) + " (time n and n triples)");
    in.checkTimeOrder(scan.t, LineReader::TimeOrder::kIncreasing);
    scan.detections.reserve(n);
    for (int k = 0; k < n; ++k) {
      const std::size_t f = 2 + 3 * static_cast<std::size_t>(k);
      VictoriaTreeDetection d;
      d.range = in.range(f, "range");
      const double angle = in.number(f + 1, "laser angle");
      if (angle < 0.0 || angle > core::kPi) in.fail("laser angle must be within [0, pi]");
      d.bearing = core::wrapAngle(angle - core::kPi / 2);
      d.diameter = in.nonNegative(f + 2, "diameter");
      scan.detections.push_back(d);
    }
    scans.push_back(std::move(scan));
  }
  if (scans.empty()) in.failNoRows("laser rows (time n r1 a1 d1 ...)");
  return scans;
}

std::vector<VictoriaGpsFix> readGps(const std::string& path) {
  LineReader in(path);
  std::vector<VictoriaGpsFix> rows;
  while (in.next()) {
    in.expectFields(3, "GPS row (time x y)");
    VictoriaGpsFix g{in.time(0, "time"), in.coordinate(1, "x"), in.coordinate(2, "y")};
    in.checkTimeOrder(g.t, LineReader::TimeOrder::kIncreasing);
    rows.push_back(g);
  }
  if (rows.empty()) in.failNoRows("GPS rows (time x y)");
  return rows;
}

/// Time averages of the sample-and-hold odometry signal over increasing intervals.
class HeldOdometryAverager {
 public:
  explicit HeldOdometryAverager(const std::vector<VictoriaOdometrySample>& samples) : s_(samples) {}

  /// The sample in effect at t (the first sample before the log starts).
  const VictoriaOdometrySample& at(double t) {
    seek(t);
    return s_[j_];
  }

  /// Mean (speed, steering) over [a, b], b > a; a must not decrease between calls.
  ControlVec average(double a, double b) {
    seek(a);
    double speed = 0.0, steering = 0.0, t = a;
    std::size_t j = j_;
    while (t < b) {
      const double next = j + 1 < s_.size() ? s_[j + 1].t : std::numeric_limits<double>::infinity();
      const double end = std::min(next, b);
      speed += s_[j].speed * (end - t);
      steering += s_[j].steering * (end - t);
      t = end;
      if (t >= next) ++j;
    }
    ControlVec o(2);
    o << speed / (b - a), steering / (b - a);
    return o;
  }

 private:
  void seek(double t) {
    while (j_ + 1 < s_.size() && s_[j_ + 1].t <= t) ++j_;
  }
  const std::vector<VictoriaOdometrySample>& s_;
  std::size_t j_ = 0;
};

void checkOptions(const std::string& dir, const VictoriaRawOptions& o) {
  auto bad = [&](const std::string& what) {
    throw core::InputError(dir, 0, "invalid option: " + what);
  };
  if (o.max_scans == 0 || o.max_scans < -1) bad("max_scans must be positive or -1 (all)");
  if (!(o.sigma_speed > 0.0) || !(o.sigma_steering > 0.0)) bad("odometry sigmas must be positive");
  if (!(o.odometry_sample_period >= 0.0)) bad("odometry_sample_period must be >= 0");
  if (!(o.sigma_range > 0.0) || !(o.sigma_bearing > 0.0))
    bad("measurement sigmas must be positive");
  if (!(o.min_range <= o.max_range) || !(o.min_diameter <= o.max_diameter))
    bad("empty range or diameter window");
  if (!(o.start_sigma_xy > 0.0) || !(o.start_sigma_phi > 0.0)) bad("start sigmas must be positive");
  if (!(o.car.L > 0.0)) bad("wheelbase L must be positive");
}

}  // namespace

VictoriaRawData loadVictoriaParkRaw(const std::string& dir, const VictoriaRawOptions& options) {
  checkOptions(dir, options);
  VictoriaRawData data;
  data.dir = dir;
  data.odometry = readOdometry(dir + "/vp_odometry.txt");
  data.scans = readScans(dir + "/vp_laser_trees.txt", options.max_scans);
  data.gps = readGps(dir + "/vp_gps.txt");
  return data;
}

core::Recording toRecording(const VictoriaRawData& data, const VictoriaRawOptions& options) {
  checkOptions(data.dir, options);
  if (data.odometry.empty() || data.scans.empty())
    throw core::InputError(data.dir, 0, "no odometry or no laser frames to build a recording from");

  core::Recording rec;
  rec.source = data.dir;
  rec.motion = std::make_shared<models::AckermannModel>(options.car);
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start << (data.gps.empty() ? 0.0 : data.gps.front().x),
      (data.gps.empty() ? 0.0 : data.gps.front().y), core::wrapAngle(options.start_heading);
  rec.start_cov = Eigen::Vector3d(options.start_sigma_xy * options.start_sigma_xy,
                                  options.start_sigma_xy * options.start_sigma_xy,
                                  options.start_sigma_phi * options.start_sigma_phi)
                      .asDiagonal();

  MeasCov R(2, 2);
  R << options.sigma_range * options.sigma_range, 0, 0,
      options.sigma_bearing * options.sigma_bearing;
  HeldOdometryAverager odometry(data.odometry);
  const std::size_t n = data.scans.size();
  rec.steps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const VictoriaLaserScan& scan = data.scans[k];
    core::Step& step = rec.steps[k];
    step.t = scan.t;
    double dt;
    if (k + 1 < n) {
      dt = data.scans[k + 1].t - scan.t;
      step.control = odometry.average(scan.t, data.scans[k + 1].t);
    } else {
      // The last control is never applied (recording.h): the sample in effect, previous dt.
      dt = n > 1 ? scan.t - data.scans[k - 1].t : 1.0;
      const VictoriaOdometrySample& s = odometry.at(scan.t);
      step.control = ControlVec(2);
      step.control << s.speed, s.steering;
    }
    const double scale =
        options.odometry_sample_period > 0.0 ? options.odometry_sample_period / dt : 1.0;
    step.Q = ControlCov::Zero(2, 2);
    step.Q(0, 0) = options.sigma_speed * options.sigma_speed * scale;
    step.Q(1, 1) = options.sigma_steering * options.sigma_steering * scale;
    // Hostile inputs (scan times 1e-308 or 1e308 apart, speeds near 1e308) would otherwise give
    // an infinite control or a zero or infinite noise.
    if (!std::isfinite(dt) || !step.control.allFinite())
      throw core::InputError(
          data.dir + "/vp_laser_trees.txt", scan.line,
          "the odometry averaged from this scan to the next is not finite (expected "
          "scan times and odometry values of a plausible size)");
    if (!(std::min(step.Q(0, 0), step.Q(1, 1)) >= std::numeric_limits<double>::min()) ||
        !step.Q.allFinite())
      throw core::InputError(data.dir + "/vp_laser_trees.txt", scan.line,
                             "the interval of " + std::to_string(dt) +
                                 " s to the next scan gives a control noise out of range (expected "
                                 "scans a plausible interval apart)");

    for (const VictoriaTreeDetection& d : scan.detections) {
      if (!(d.range > options.min_range && d.range < options.max_range)) continue;
      if (d.diameter < options.min_diameter || d.diameter > options.max_diameter) continue;
      core::Observation obs;
      obs.landmark_id = -1;
      obs.z = MeasVec(2);
      obs.z << d.range, d.bearing;
      obs.R = R;
      obs.line = scan.line;
      step.observations.push_back(obs);
    }
  }
  return rec;
}

}  // namespace ocslam::io
