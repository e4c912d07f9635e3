#include "ocslam/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/sim/random.h"

namespace ocslam::sim {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
/// The inner block is shrunk by this much for the line-of-sight test, so that corners lying on
/// its walls are not hidden by the wall they sit on.
constexpr double kOcclusionMargin = 0.01;
constexpr std::size_t kMaxPoses = 10'000'000;
/// The most decimals an output may be rounded to: a double holds 15 significant decimal digits.
constexpr int kMaxOutputDecimals = 15;

enum class Stream : std::uint32_t { kMap = 1, kNoise = 2, kKnownSubset = 3 };

Engine makeEngine(std::uint64_t seed, Stream stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream)};
  return Engine(seq);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("simulate: " + what);
}

bool positiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

/// Rounds to `decimals` decimal digits (none if decimals < 0). n / 10^d is the double nearest
/// to the decimal n 10^-d, so the corner-log writer prints at most d decimals for it.
class Resolution {
 public:
  explicit Resolution(int decimals) : decimals_(decimals) {
    constexpr double kDecimalBase = 10.0;
    for (int i = 0; i < decimals; ++i) scale_ *= kDecimalBase;  // exact up to 1e22
  }
  double operator()(double x) const { return decimals_ < 0 ? x : std::round(x * scale_) / scale_; }
  /// Like operator() but never below one unit of the resolution (for standard deviations).
  double positive(double x) const {
    return decimals_ < 0 ? x : std::max(1.0, std::round(x * scale_)) / scale_;
  }
  /// Like operator() but stays inside (-pi, pi].
  double angle(double a) const {
    if (decimals_ < 0) return a;
    double n = std::round(a * scale_);
    if (n / scale_ > core::kPi) n -= 1.0;
    if (n / scale_ <= -core::kPi) n += 1.0;
    return n / scale_;
  }

 private:
  int decimals_;
  double scale_ = 1.0;
};

/// Everything the common generator needs from a scenario.
struct World {
  std::string source;
  double dt = 1.0;
  std::size_t poses = 0;
  std::function<Eigen::Vector2d(std::size_t)> command;  ///< true (v, w) applied from pose k
  double wheel_base = 0.5;
  double wheel_sigma = 0.0;
  double turn_rate_sigma = 0.0;            ///< > 0: sw of the turn rate, replacing the wheels' one
  std::vector<Eigen::Vector2d> landmarks;  ///< by id
  /// True if the landmark at p_L, with true measurement z, is measured from pose x.
  std::function<bool(const core::Pose2& x, const Eigen::Vector2d& p_L, const MeasVec& z)> visible;
  std::function<double(double)> range_sigma;  ///< sr as a function of the true range
  double bearing_sigma = 0.0;
  int decimals = -1;
  double start_sigma_xy = 0.0, start_sigma_phi = 0.0;
  bool noise = true;
  bool bearing_only = false;  ///< bearing-only sensor (range_sigma unused)
};

core::Recording generate(const World& world, std::uint64_t seed) {
  core::Recording rec;
  rec.source = world.source + " seed=" + std::to_string(seed);
  const auto motion = std::make_shared<models::UnicycleModel>();
  const auto measurement = std::make_shared<models::RangeBearingModel>();
  rec.motion = motion;
  if (world.bearing_only)
    rec.measurement = std::make_shared<models::BearingOnlyModel>();
  else
    rec.measurement = measurement;

  Engine rng = makeEngine(seed, Stream::kNoise);
  StandardNormal gauss;
  const Resolution resolution(world.noise ? world.decimals : -1);
  const double a = world.wheel_base, sigma = world.wheel_sigma;
  const bool own_turn_rate = world.turn_rate_sigma > 0.0;
  const double sv = sigma / kSqrt2;  // noise of v from the wheels; of w from them or its own
  const double sw = own_turn_rate ? world.turn_rate_sigma : kSqrt2 * sigma / a;
  const double sb = world.bearing_sigma;

  core::Pose2 x = core::Pose2::Zero();
  rec.start = x;
  rec.start_cov = Eigen::Vector3d(world.start_sigma_xy * world.start_sigma_xy,
                                  world.start_sigma_xy * world.start_sigma_xy,
                                  world.start_sigma_phi * world.start_sigma_phi)
                      .asDiagonal();
  rec.steps.reserve(world.poses);
  rec.truth.reserve(world.poses);
  for (std::size_t k = 0; k < world.poses; ++k) {
    if (k > 0) {
      ControlVec o(2);
      o << world.command(k - 1);
      x = motion->propagate(x, o, world.dt);  // the true motion: noise-free discrete unicycle
    }
    rec.truth.push_back(x);

    core::Step step;
    step.t = static_cast<double>(k) * world.dt;
    const Eigen::Vector2d cmd = world.command(k);
    step.control.resize(2);
    if (world.noise) {
      const double n_r = gauss(rng), n_l = gauss(rng);
      const double v_r = cmd(0) + cmd(1) * a / 2 + sigma * n_r;
      const double v_l = cmd(0) - cmd(1) * a / 2 + sigma * n_l;
      // With its own sigma the turn rate takes the wheels' difference, (n_r - n_l) / sqrt(2) ~
      // N(0, 1), which is independent of their sum (v's noise).
      const double w = own_turn_rate ? cmd(1) + sw * (n_r - n_l) / kSqrt2 : (v_r - v_l) / a;
      step.control << resolution((v_r + v_l) / 2), resolution(w);
    } else {
      step.control << cmd(0), cmd(1);
    }
    step.Q = Eigen::Vector2d(sv * sv, sw * sw).asDiagonal();

    for (std::size_t id = 0; id < world.landmarks.size(); ++id) {
      const Eigen::Vector2d& p_L = world.landmarks[id];
      const MeasVec z_true = measurement->predict(x, p_L);
      if (!world.visible(x, p_L, z_true)) continue;
      if (world.bearing_only) {
        core::Observation obs;
        obs.landmark_id = static_cast<int>(id);
        obs.z.resize(1);
        obs.z << (world.noise ? resolution.angle(core::wrapAngle(z_true(1) + sb * gauss(rng)))
                              : core::wrapAngle(z_true(1)));
        obs.R = MeasCov::Constant(1, 1, sb * sb);
        step.observations.push_back(std::move(obs));
        continue;
      }
      const double sr = resolution.positive(world.range_sigma(z_true(0)));
      core::Observation obs;
      obs.landmark_id = static_cast<int>(id);
      obs.z.resize(2);
      if (world.noise) {
        double range = 0.0;
        do {  // a range <= 0 cannot be written (>= 9 sigma away by default): redraw
          range = resolution(z_true(0) + sr * gauss(rng));
        } while (!(range > 0.0));
        const double bearing = resolution.angle(core::wrapAngle(z_true(1) + sb * gauss(rng)));
        obs.z << range, bearing;
      } else {
        obs.z << z_true(0), core::wrapAngle(z_true(1));
      }
      obs.R = Eigen::Vector2d(sr * sr, sb * sb).asDiagonal();
      step.observations.push_back(std::move(obs));
    }
    rec.steps.push_back(std::move(step));
  }
  for (std::size_t id = 0; id < world.landmarks.size(); ++id)
    rec.truth_landmarks[static_cast<int>(id)] = world.landmarks[id];
  return rec;
}

std::string noiseTag(bool noise) { return noise ? "noise=on" : "noise=off"; }

// ---- circle (Section VII-A) ----------------------------------------------------------------

void validate(const CircleScenario& s) {
  require(s.loops >= 1, "loops must be >= 1");
  require(positiveFinite(s.v), "v must be positive");
  require(std::isfinite(s.w) && s.w != 0.0, "w must be non-zero");
  require(positiveFinite(s.dt), "dt must be positive");
  require(std::abs(s.w) * s.dt < core::kPi, "|w| dt must be below pi");
  require(positiveFinite(s.wheel_base), "wheel_base must be positive");
  require(positiveFinite(s.wheel_noise_fraction),
          "wheel_noise_fraction must be positive (use noise = false for exact data)");
  require(std::isfinite(s.turn_rate_noise_fraction) && s.turn_rate_noise_fraction >= 0.0,
          "turn_rate_noise_fraction must be >= 0 (0: the wheels' noise)");
  require(s.landmarks >= 0, "landmarks must be >= 0");
  const double radius = trajectoryCircle(s).radius;
  require(s.landmark_min_offset >= 0.0 && s.landmark_min_offset < s.landmark_max_offset &&
              s.landmark_max_offset < radius,
          "landmark offsets must satisfy 0 <= min < max < radius");
  require(s.min_range >= 0.0 && s.min_range < s.max_range && std::isfinite(s.max_range),
          "ranges must satisfy 0 <= min_range < max_range");
  require(positiveFinite(s.range_noise_fraction), "range_noise_fraction must be positive");
  require(positiveFinite(s.bearing_noise), "bearing_noise must be positive");
  require(positiveFinite(s.start_sigma_xy) && positiveFinite(s.start_sigma_phi),
          "start sigmas must be positive");
  require(poseCount(s) <= kMaxPoses, "too many poses");
}

/// M points uniform by area in {r in [R-max, R-min]} u {r in [R+min, R+max]} around the centre.
std::vector<Eigen::Vector2d> circleLandmarks(const CircleScenario& s) {
  const Circle circle = trajectoryCircle(s);
  const double R = circle.radius;
  const double in_lo = (R - s.landmark_max_offset) * (R - s.landmark_max_offset);
  const double in_hi = (R - s.landmark_min_offset) * (R - s.landmark_min_offset);
  const double out_lo = (R + s.landmark_min_offset) * (R + s.landmark_min_offset);
  const double out_hi = (R + s.landmark_max_offset) * (R + s.landmark_max_offset);
  const double area_in = in_hi - in_lo, area_out = out_hi - out_lo;  // over pi

  Engine rng = makeEngine(s.map_seed, Stream::kMap);
  std::vector<Eigen::Vector2d> landmarks;
  for (int i = 0; i < s.landmarks; ++i) {
    const double u = uniformReal(rng, 0.0, 1.0) * (area_in + area_out);
    const double r2 = u < area_in ? in_lo + u : out_lo + (u - area_in);
    const double theta = 2.0 * core::kPi * uniformReal(rng, 0.0, 1.0);
    const double r = std::sqrt(r2);
    landmarks.push_back(circle.centre + r * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
  }
  return landmarks;
}

// ---- indoor (Section VIII-A) ---------------------------------------------------------------

struct SquarePlan {
  std::size_t straight_steps = 0, turn_steps = 0;
  double v = 0.0, w = 0.0;  // actual straight speed and turn rate
};

SquarePlan squarePlan(const IndoorScenario& s) {
  SquarePlan plan;
  plan.straight_steps = static_cast<std::size_t>(std::max(1.0, std::round(s.side / (s.v * s.dt))));
  plan.turn_steps =
      static_cast<std::size_t>(std::max(1.0, std::round((core::kPi / 2) / (s.turn_rate * s.dt))));
  plan.v = s.side / (static_cast<double>(plan.straight_steps) * s.dt);
  plan.w = (core::kPi / 2) / (static_cast<double>(plan.turn_steps) * s.dt);
  return plan;
}

void validate(const IndoorScenario& s) {
  require(s.loops >= 1, "loops must be >= 1");
  require(positiveFinite(s.side), "side must be positive");
  require(positiveFinite(s.v), "v must be positive");
  require(positiveFinite(s.turn_rate), "turn_rate must be positive");
  require(positiveFinite(s.dt), "dt must be positive");
  require(s.turn_rate * s.dt < core::kPi, "turn_rate dt must be below pi");
  require(positiveFinite(s.wheel_base), "wheel_base must be positive");
  require(positiveFinite(s.wheel_noise),
          "wheel_noise must be positive (use noise = false for exact data)");
  require(positiveFinite(s.corridor_half_width) && 2 * s.corridor_half_width < s.side,
          "corridor_half_width must be positive and below side / 2");
  require(s.landmarks >= 0, "landmarks must be >= 0");
  require(s.known_landmarks >= 0 && s.known_landmarks <= s.landmarks,
          "known_landmarks must be within [0, landmarks]");
  require(positiveFinite(s.known_sigma), "known_sigma must be positive");
  require(s.min_landmark_spacing >= 0.0 && std::isfinite(s.min_landmark_spacing),
          "min_landmark_spacing must be >= 0");
  require(s.min_range >= 0.0 && s.min_range < s.max_range && std::isfinite(s.max_range),
          "ranges must satisfy 0 <= min_range < max_range");
  require(positiveFinite(s.half_field_of_view), "half_field_of_view must be positive");
  require(positiveFinite(s.range_noise_base) && s.range_noise_fraction >= 0.0 &&
              std::isfinite(s.range_noise_fraction),
          "range noise must be positive");
  require(positiveFinite(s.bearing_noise), "bearing_noise must be positive");
  require(s.output_decimals <= kMaxOutputDecimals,
          "output_decimals must be <= " + std::to_string(kMaxOutputDecimals));
  require(positiveFinite(s.start_sigma_xy) && positiveFinite(s.start_sigma_phi),
          "start sigmas must be positive");
  require(poseCount(s) <= kMaxPoses, "too many poses");
}

/// The point at arc length `s` along the square [lo, lo + len]^2, counter-clockwise from (lo, lo).
Eigen::Vector2d pointOnSquare(double lo, double len, double s) {
  const int edge = std::min(3, static_cast<int>(s / len));
  const double u = s - edge * len, hi = lo + len;
  switch (edge) {
    case 0:
      return {lo + u, lo};
    case 1:
      return {hi, lo + u};
    case 2:
      return {hi - u, hi};
    default:
      return {lo, hi - u};
  }
}

std::vector<Eigen::Vector2d> indoorLandmarks(const IndoorScenario& s) {
  const double h = s.corridor_half_width;
  const double outer_lo = -h, outer_len = s.side + 2 * h;
  const double inner_lo = h, inner_len = s.side - 2 * h;
  const std::vector<Eigen::Vector2d> wall_corners = {{outer_lo, outer_lo},
                                                     {outer_lo + outer_len, outer_lo},
                                                     {outer_lo + outer_len, outer_lo + outer_len},
                                                     {outer_lo, outer_lo + outer_len},
                                                     {inner_lo, inner_lo},
                                                     {inner_lo + inner_len, inner_lo},
                                                     {inner_lo + inner_len, inner_lo + inner_len},
                                                     {inner_lo, inner_lo + inner_len}};
  std::vector<Eigen::Vector2d> landmarks;
  for (const Eigen::Vector2d& c : wall_corners)
    if (static_cast<int>(landmarks.size()) < s.landmarks) landmarks.push_back(c);

  Engine rng = makeEngine(s.map_seed, Stream::kMap);
  const double outer_total = 4 * outer_len, total = outer_total + 4 * inner_len;
  const std::size_t max_attempts = 1000 * static_cast<std::size_t>(s.landmarks) + 1000;
  std::size_t attempts = 0;
  while (static_cast<int>(landmarks.size()) < s.landmarks) {
    require(++attempts <= max_attempts,
            "cannot place the landmarks on the walls with the requested spacing");
    const double u = uniformReal(rng, 0.0, total);
    const Eigen::Vector2d p = u < outer_total ? pointOnSquare(outer_lo, outer_len, u)
                                              : pointOnSquare(inner_lo, inner_len, u - outer_total);
    const bool too_close = std::any_of(
        landmarks.begin(), landmarks.end(),
        [&](const Eigen::Vector2d& q) { return (p - q).norm() < s.min_landmark_spacing; });
    if (!too_close) landmarks.push_back(p);
  }
  return landmarks;
}

/// KNOWN ids: the wall corners (ids 0-7) first, then a random subset of the others.
std::vector<int> indoorKnownIds(const IndoorScenario& s) {
  Engine rng = makeEngine(s.map_seed, Stream::kKnownSubset);
  std::vector<int> ids;
  const int corners = std::min(8, s.landmarks);
  for (int id = 0; id < std::min(corners, s.known_landmarks); ++id) ids.push_back(id);
  std::vector<int> others;
  for (int id = corners; id < s.landmarks; ++id) others.push_back(id);
  for (std::size_t i = 0; static_cast<int>(ids.size()) < s.known_landmarks; ++i) {
    // Partial Fisher-Yates: pick others[i] from the not yet picked others[i..].
    const std::uint64_t pick = uniformInteger(rng, i, others.size() - 1);
    std::swap(others[i], others[static_cast<std::size_t>(pick)]);
    ids.push_back(others[i]);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

/// True if the segment a-b has a part of positive length inside the box [lo, hi]^2
/// (Liang-Barsky clipping).
bool segmentEntersBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double lo, double hi) {
  double t_enter = 0.0, t_exit = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int i = 0; i < 2; ++i) {
    const double p[2] = {-d(i), d(i)};
    const double q[2] = {a(i) - lo, hi - a(i)};
    for (int j = 0; j < 2; ++j) {
      if (p[j] == 0.0) {
        if (q[j] < 0.0) return false;  // parallel to this side and outside it
        continue;
      }
      const double t = q[j] / p[j];
      if (p[j] < 0.0)
        t_enter = std::max(t_enter, t);
      else
        t_exit = std::min(t_exit, t);
    }
  }
  return t_enter < t_exit;
}

}  // namespace

Circle trajectoryCircle(const CircleScenario& s) {
  const double step = s.v * s.dt, turn = s.w * s.dt;
  const double signed_radius = step / (2.0 * std::sin(turn / 2.0));
  Circle c;
  c.centre = Eigen::Vector2d(step / 2.0, signed_radius * std::cos(turn / 2.0));
  c.radius = std::abs(signed_radius);
  return c;
}

std::size_t poseCount(const CircleScenario& s) {
  return static_cast<std::size_t>(
             std::llround(s.loops * 2.0 * core::kPi / (std::abs(s.w) * s.dt))) +
         1;
}

std::size_t poseCount(const IndoorScenario& s) {
  const SquarePlan plan = squarePlan(s);
  return static_cast<std::size_t>(s.loops) * 4 * (plan.straight_steps + plan.turn_steps) + 1;
}

core::Recording simulate(const CircleScenario& s, std::uint64_t seed) {
  validate(s);
  World world;
  world.source = std::string(s.bearing_only ? "sim:table2" : "sim:table1") +
                 " loops=" + std::to_string(s.loops) + " landmarks=" + std::to_string(s.landmarks) +
                 " map_seed=" + std::to_string(s.map_seed) + " " + noiseTag(s.noise);
  if (s.turn_rate_noise_fraction > 0.0) {
    char tag[64];
    std::snprintf(tag, sizeof tag, " turn_rate_noise_fraction=%g", s.turn_rate_noise_fraction);
    world.source += tag;
  }
  world.dt = s.dt;
  world.poses = poseCount(s);
  const Eigen::Vector2d command(s.v, s.w);
  world.command = [command](std::size_t) { return command; };
  world.wheel_base = s.wheel_base;
  world.wheel_sigma = s.wheel_noise_fraction * s.v;  // sigma = 2% v for each wheel
  world.turn_rate_sigma = s.turn_rate_noise_fraction * std::abs(s.w);
  world.landmarks = circleLandmarks(s);
  const double min_range = s.min_range, max_range = s.max_range;
  world.visible = [min_range, max_range](const core::Pose2&, const Eigen::Vector2d&,
                                         const MeasVec& z) {
    return z(0) >= min_range && z(0) <= max_range;
  };
  const double fraction = s.range_noise_fraction;
  world.range_sigma = [fraction](double range) { return fraction * range; };
  world.bearing_sigma = s.bearing_noise;
  world.start_sigma_xy = s.start_sigma_xy;
  world.start_sigma_phi = s.start_sigma_phi;
  world.noise = s.noise;
  world.bearing_only = s.bearing_only;
  return generate(world, seed);
}

// The values set below are the paper's setups, each named by the field it sets and explained
// beside it (docs/simulation.md).
// NOLINTBEGIN(readability-magic-numbers)
CircleScenario table2Scenario() {
  CircleScenario s;                           // Section VII-B: "the same simulation setup", with
  s.v = 0.5;                                  // v = 0.5 m/s on the same circle (radius v/w = 10 m),
  s.w = 0.05;                                 //
  s.wheel_noise_fraction = 0.01;              // sigma = 1% v per wheel,
  s.bearing_noise = 2.0 * core::kPi / 180.0;  // bearing sigma 2 deg,
  s.bearing_only = true;                      // no range
  return s;
}

CircleScenario table2LowNoiseScenario() {
  CircleScenario s = table2Scenario();
  s.turn_rate_noise_fraction = 0.01;  // sigma_w = 1% of w = 5e-4 rad/s
  return s;
}
// NOLINTEND(readability-magic-numbers)

core::Recording simulate(const IndoorScenario& s, std::uint64_t seed) {
  validate(s);
  const SquarePlan plan = squarePlan(s);
  World world;
  world.source = "sim:indoor loops=" + std::to_string(s.loops) +
                 " landmarks=" + std::to_string(s.landmarks) +
                 " known=" + std::to_string(s.known_landmarks) +
                 " map_seed=" + std::to_string(s.map_seed) + " " + noiseTag(s.noise);
  world.dt = s.dt;
  world.poses = poseCount(s);
  world.command = [plan](std::size_t k) {
    const std::size_t in_side = k % (plan.straight_steps + plan.turn_steps);
    return in_side < plan.straight_steps ? Eigen::Vector2d(plan.v, 0.0)
                                         : Eigen::Vector2d(0.0, plan.w);
  };
  world.wheel_base = s.wheel_base;
  world.wheel_sigma = s.wheel_noise;
  world.landmarks = indoorLandmarks(s);
  const double block_lo = s.corridor_half_width + kOcclusionMargin;
  const double block_hi = s.side - s.corridor_half_width - kOcclusionMargin;
  const double min_range = s.min_range, max_range = s.max_range;
  const double half_fov = s.half_field_of_view;
  world.visible = [=](const core::Pose2& x, const Eigen::Vector2d& p_L, const MeasVec& z) {
    return z(0) >= min_range && z(0) <= max_range && std::abs(z(1)) <= half_fov &&
           (block_lo >= block_hi || !segmentEntersBox(x.head<2>(), p_L, block_lo, block_hi));
  };
  const double base = s.range_noise_base, fraction = s.range_noise_fraction;
  world.range_sigma = [base, fraction](double range) { return base + fraction * range; };
  world.bearing_sigma = s.bearing_noise;
  world.decimals = s.output_decimals;
  world.start_sigma_xy = s.start_sigma_xy;
  world.start_sigma_phi = s.start_sigma_phi;
  world.noise = s.noise;

  core::Recording rec = generate(world, seed);
  for (int id : indoorKnownIds(s)) {
    core::KnownLandmark known;
    known.p = world.landmarks[static_cast<std::size_t>(id)];
    known.sigma = s.known_sigma;
    rec.known[id] = known;
  }
  return rec;
}

}  // namespace ocslam::sim
