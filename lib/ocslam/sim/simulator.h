#pragma once
// Seeded simulator of 2-D landmark SLAM recordings with truth (docs/simulation.md).
//
// Both scenarios share one generative model, the one every ocslam filter assumes:
//   * the robot truly moves with the noise-free commanded (v, w) through the discrete unicycle
//     model of the corner log (x += v dt cos(phi), y += v dt sin(phi), phi += w dt);
//   * odometry is a differential drive: the true wheel speeds v_r = v + w a/2, v_l = v - w a/2
//     get independent N(0, sigma^2) noise and are turned back into v = (v_r + v_l)/2,
//     w = (v_r - v_l)/a (Section VII-A), so the noise of (v, w) is uncorrelated with
//     sv = sigma / sqrt(2), sw = sqrt(2) sigma / a (written to ODOM, Q = diag(sv^2, sw^2));
//     CircleScenario::turn_rate_noise_fraction > 0 replaces the turn rate's noise by its own
//     sigma_w (see there), and that sigma_w is what ODOM carries;
//   * every landmark in the sensor's field of view gives one range-bearing (or, with
//     CircleScenario::bearing_only, one bearing) measurement per pose,
//     z = h(x_R, p_L) + n, n ~ N(0, diag(sr^2, sb^2)), bearing wrapped to (-pi, pi]; a noisy range
//     <= 0 (at least 9 sigma below the true range in both default scenarios) is redrawn;
//   * pose k is at time k dt; the last pose also gets an ODOM line (the next command, measured),
//     whose velocities no estimator applies; measurements are taken at every pose, pose 0 too;
//   * the initial estimate is the true start pose (0, 0, 0) with START sigmas
//     (start_sigma_xy, start_sigma_xy, start_sigma_phi).
//
// Randomness: std::mt19937_64 through ocslam's own samplers (sim/random.h), whose algorithms
// are documented (docs/simulation.md, "Random numbers"), so a seed gives the same recording with
// any standard library. Independent streams, each seeded with
// std::seed_seq{low 32 bits, high 32 bits, stream tag}: from map_seed the map stream (landmark
// positions) and the KNOWN-subset stream (one fixed map for all runs of a study), from seed the
// noise stream (odometry and measurement noise). Per pose the noise stream is drawn in a fixed
// order: right wheel, left wheel, then (range, bearing) for each visible landmark by id.
//
// Landmark ids are 0..M-1; truth_landmarks holds every landmark (observed or not).
// Invalid parameters throw std::invalid_argument.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "ocslam/core/angles.h"
#include "ocslam/core/recording.h"

namespace ocslam::sim {

/// The paper's simulation of Section VII-A / Table I: 10 loops on a circle of radius
/// v/w = 10 m, 20 landmarks near the path, very noisy sensors.
// The defaults below are the scenario's parameters, each named by its field and documented
// there (.clang-tidy: readability-magic-numbers asks for exactly that).
// NOLINTBEGIN(readability-magic-numbers)
struct CircleScenario {
  // Trajectory: constant commanded velocities, counter-clockwise.
  int loops = 10;    ///< loops around the circle
  double v = 0.25;   ///< m/s, linear velocity
  double w = 0.025;  ///< rad/s, angular velocity (non-zero; radius v/w = 10 m)
  double dt = 1.0;   ///< s, time between poses
  // Odometry (differential drive).
  double wheel_base = 0.5;             ///< m, a: distance between the drive wheels
  double wheel_noise_fraction = 0.02;  ///< per-wheel velocity sigma as a fraction of v (2% v)
  /// 0 (the paper's setup): the turn rate's noise comes from the wheels, sw = sqrt(2) sigma / a.
  /// > 0: the turn rate is measured with its own noise, sigma_w = turn_rate_noise_fraction |w|
  /// (rad/s), independent of v's, which keeps the wheels' sv = sigma / sqrt(2) (docs/simulation.md,
  /// "table2-low-noise"). The noise stream still draws the two wheels per pose, so a seed gives
  /// the same v and measurement noise either way: w = w_cmd + sigma_w (n_r - n_l) / sqrt(2).
  double turn_rate_noise_fraction = 0.0;
  // Map (drawn from map_seed).
  int landmarks = 20;                ///< M, uniformly by area in the two annuli around the path
  double landmark_min_offset = 0.5;  ///< m, annuli: radius from the circle centre within
  double landmark_max_offset = 5.0;  ///< [R - max, R - min] or [R + min, R + max]
  std::uint64_t map_seed = 1;
  // Range-bearing sensor, 360 degree field of view.
  double max_range = 5.0;                           ///< m, sensing range
  double min_range = 0.5;                           ///< m, no measurement closer than this
  double range_noise_fraction = 0.10;               ///< sr = 10% of the true distance
  double bearing_noise = 10.0 * core::kPi / 180.0;  ///< rad, sb = 10 deg
  // Prior of the start pose (START line).
  double start_sigma_xy = 1e-3;   ///< m
  double start_sigma_phi = 1e-4;  ///< rad
  /// False: zero-noise recording (odometry and measurements exact; the sigmas are still written).
  bool noise = true;
  /// True: bearing-only measurements z = atan2(r_y, r_x) + n, n ~ N(0, sb^2) (Section VII-B);
  /// visibility is still decided by the true range. The noise stream then draws one bearing
  /// per visible landmark (no range).
  bool bearing_only = false;
};
// NOLINTEND(readability-magic-numbers)

/// The paper's bearing-only simulation of Section VII-B / Table II: the Table I circle and
/// landmarks at v = 0.5 m/s (w = 0.05 rad/s, radius v/w = 10 m, 10 loops in 1258 poses),
/// per-wheel noise 1% v, bearing-only sensor with sb = 2 deg.
CircleScenario table2Scenario();

/// Table II with the heading noise reduced (docs/simulation.md, "table2-low-noise"): the
/// turn rate measured with sigma_w = 1% of w (5e-4 rad/s instead of the wheels' 0.0141 rad/s),
/// everything else as table2Scenario().
CircleScenario table2LowNoiseScenario();

/// The circle the discrete unicycle trajectory of a CircleScenario lies on: its poses are the
/// vertices of a regular polygon with side v dt and exterior angle w dt inscribed in the circle
/// of radius |v dt / (2 sin(w dt / 2))| (10.00026 m for Table I; v/w as dt -> 0) with centre
/// (v dt / 2, v dt / (2 tan(w dt / 2))) (about (0.125, 9.9995) for Table I; (0, v/w) as dt -> 0).
struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};
Circle trajectoryCircle(const CircleScenario& scenario);

/// Number of poses: round(loops 2 pi / (|w| dt)) + 1 (2514 for Table I).
std::size_t poseCount(const CircleScenario& scenario);

/// Shaped like the indoor experiment of Section VIII-A: 11 loops around a 20 m square in an
/// office corridor, about 63 corner features of which 20 are known from the blueprints,
/// laser-extracted corners observed by range and bearing, wheel odometry.
///
/// Geometry: the path is the square with corners (0,0), (side,0), (side,side), (0,side), driven
/// counter-clockwise from (0,0) heading 0. The corridor walls are corridor_half_width either
/// side of the path: the inner wall bounds the solid block [h, side-h]^2 (h = corridor half
/// width), the outer wall is the square [-h, side+h]^2. Only the inner block blocks the view.
///
/// Motion per side: n = round(side / (v dt)) steps straight at v' = side / (n dt) (v' = v when
/// v dt divides the side: 50 steps at 0.4 m/s), then a turn in place at each corner:
/// m = round((pi/2) / (turn_rate dt)) steps at w' = (pi/2) / (m dt) (4 steps at pi/8 rad/s).
/// Turning in place keeps the path exactly on the square. Table defaults: 216 steps a loop,
/// 2377 poses, 39.6 minutes (the paper's run: about 40 minutes).
///
/// Landmarks: ids 0-3 are the outer wall's corners, 4-7 the inner block's corners, the others
/// lie on the walls at positions uniform by wall length, at least min_landmark_spacing from
/// every other landmark. KNOWN: the wall corners first, then a random subset of the others, up
/// to known_landmarks; a KNOWN position is the true position, with sigma known_sigma.
///
/// Sensor (laser corner extractor, like a SICK LMS200's): a corner is measured when its true
/// range is within [min_range, max_range], its true bearing within +-half_field_of_view, and the
/// segment to it does not enter the inner block (shrunk by 1 cm, so corners on the block's
/// walls stay visible). sr = range_noise_base + range_noise_fraction * true range.
///
/// Size: sensor outputs (measured v, w, range, bearing, and sr) are rounded to output_decimals
/// decimal digits when noise is on (the sensor's resolution; sr is rounded before the noise is
/// drawn, so the written sr is the sigma used). The rounding error, at most 5e-7, is below 1e-9
/// of any noise variance; it keeps data/indoor.clog under 1 MB.
// NOLINTBEGIN(readability-magic-numbers): the scenario's named parameters, as above
struct IndoorScenario {
  // Trajectory.
  int loops = 11;
  double side = 20.0;                ///< m, side of the square path
  double v = 0.4;                    ///< m/s, commanded speed on the straight sides
  double turn_rate = core::kPi / 8;  ///< rad/s, turning in place at the corners
  double dt = 1.0;                   ///< s
  // Odometry (differential drive, Pioneer-like).
  double wheel_base = 0.4;     ///< m
  double wheel_noise = 0.004;  ///< m/s, per-wheel velocity sigma (1% of v; also when turning)
  // Map (drawn from map_seed).
  double corridor_half_width = 1.5;  ///< m, walls this far either side of the path
  int landmarks = 63;
  int known_landmarks = 20;
  double known_sigma = 0.01;          ///< m, KNOWN s (blueprint accuracy)
  double min_landmark_spacing = 0.5;  ///< m
  std::uint64_t map_seed = 1;
  // Laser corner sensor.
  double max_range = 6.0;                     ///< m
  double min_range = 0.3;                     ///< m
  double half_field_of_view = core::kPi / 2;  ///< rad, +-90 deg of forward
  double range_noise_base = 0.03;             ///< m
  double range_noise_fraction = 0.01;         ///< of the true range
  double bearing_noise = 0.0175;              ///< rad, about 1 deg
  int output_decimals = 6;                    ///< sensor resolution; < 0: full precision
  // Prior of the start pose.
  double start_sigma_xy = 1e-3;
  double start_sigma_phi = 1e-4;
  bool noise = true;
};
// NOLINTEND(readability-magic-numbers)

/// Number of poses of an IndoorScenario: loops * 4 * (n + m) + 1.
std::size_t poseCount(const IndoorScenario& scenario);

core::Recording simulate(const CircleScenario& scenario, std::uint64_t seed);
core::Recording simulate(const IndoorScenario& scenario, std::uint64_t seed);

}  // namespace ocslam::sim
