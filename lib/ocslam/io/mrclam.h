#pragma once
// Loader for one robot of a UTIAS MRCLAM dataset (Leung et al., IJRR 30(8), 2011;
// shared/datasets/mrclam7/SOURCE.md). Reads from `dir`:
//
//   Barcodes.dat               subject barcode            (subjects 1-5 robots, 6-20 landmarks)
//   Landmark_Groundtruth.dat   subject x y sd_x sd_y      -> Recording::truth_landmarks
//   RobotN_Odometry.dat        t v w                      (held until the next row)
//   RobotN_Measurement.dat     t barcode range bearing
//   RobotN_Groundtruth.dat     t x y theta                (Vicon; optional: absent in mrclam1)
//
// and builds a Recording with motion = UnicycleModel (o = (v, w)) and measurement =
// RangeBearingModel. Poses: one at every odometry row time and one at every measurement time
// that falls between rows (holding the row's v, w), so no measurement is attached late; all
// measurements with the same time share one pose. Sightings of robots (subjects 1-5) and of
// barcodes missing from Barcodes.dat are dropped and counted in MrclamReport.

#include <string>

#include "ocslam/core/input_error.h"
#include "ocslam/core/recording.h"

namespace ocslam::io {

struct MrclamOptions {
  int robot = 1;       ///< 1..5
  int max_poses = -1;  ///< keep only the first max_poses poses (-1: all)
  /// Split any interval between consecutive poses that is longer than this (s) into equal
  /// sub-steps holding the same control (0: never split).
  double max_pose_gap = 0.0;
  /// White-noise spectral densities of the odometry errors: q_v in m^2/s and q_w in rad^2/s.
  /// A step of length dt gets Q = diag(q_v / dt, q_w / dt), i.e. sv = sqrt(q_v / dt),
  /// sw = sqrt(q_w / dt). These defaults, and the two sigmas below, are the figures SOURCE.md
  /// gives for mrclam7 from Vicon residuals of all its robots, the graded robot's own
  /// included: fitMrclamNoise fits them leave-one-out instead (docs/datasets.md, "MRCLAM
  /// noise calibration").
  double velocity_noise_density = 1.5e-4;
  double turn_rate_noise_density = 1.9e-3;
  double sigma_range = 0.125;     ///< m
  double sigma_bearing = 0.0275;  ///< rad
  /// Where START comes from (docs/datasets.md, "START without Vicon").
  enum class Start {
    kAuto,  ///< kVicon with a ground-truth file, else kResection with KNOWN landmarks, else kOrigin
    kVicon,      ///< the Vicon pose at the first odometry time (an input error without it)
    kResection,  ///< resectStart: from the first sightings of the KNOWN landmarks
    kOrigin,     ///< (0, 0, 0): the robot's own frame (inconsistent with KNOWN survey priors)
  };
  Start start = Start::kAuto;
  /// Standard deviations of the start prior for kVicon and kOrigin (sub-millimetre survey; the
  /// origin then defines the frame).
  double start_sigma_xy = 1e-3;   ///< m
  double start_sigma_phi = 1e-3;  ///< rad
  /// Standard deviations of a resected START (kResection), rounded up from the RMS error of the
  /// resection against Vicon on mrclam7's five robots (0.98 m, 0.13 rad; docs/datasets.md).
  double resected_sigma_xy = 1.0;   ///< m
  double resected_sigma_phi = 0.3;  ///< rad
  /// resectStart's min_window_s (s).
  double resection_window_s = 20.0;
  /// Landmark subjects whose surveyed positions (Landmark_Groundtruth.dat) become KNOWN
  /// landmarks, as a corner log's KNOWN lines: MAP priors and the `known` scoring set. Their
  /// sigma is the larger surveyed sd, at least kMinKnownSigma. Each must be in the survey.
  std::vector<int> known_subjects;
  /// Scales applied to the commanded odometry (v' = v_scale v, w' = w_scale w) before anything
  /// else; see fitOdometryScale for calibrated values.
  double v_scale = 1.0, w_scale = 1.0;
};

/// The smallest sigma a KNOWN landmark from the survey gets (m): the survey lists 0 for some.
inline constexpr double kMinKnownSigma = 1e-3;

/// What loadMrclam throws when MrclamOptions::known_subjects cannot be met: a subject the survey
/// lacks, or (resecting START) fewer than two of them sighted. The apps name their option for
/// the subjects (--known-landmarks) after the message.
class KnownSubjectsError : public core::InputError {
 public:
  using core::InputError::InputError;
};

/// Odometry scales fitted against Vicon (docs/datasets.md, "MRCLAM odometry calibration").
struct OdometryScale {
  double v_scale = 1.0, w_scale = 1.0;
  std::vector<int> robots;  ///< the robots the fit used
  int windows = 0;          ///< 1 s windows in the fit
};

/// Fits v and w scales on every robot of `dir` except `excluded_robot` that has a ground truth
/// file: over consecutive 1 s windows, the Vicon forward displacement (along the mid-window
/// heading) against the integrated commanded v, and the wrapped Vicon heading change against the
/// integrated commanded w; each scale is the least-squares slope through the origin over all
/// windows of those robots. Never uses the excluded robot's truth. Throws core::InputError if no
/// other robot has ground truth.
OdometryScale fitOdometryScale(const std::string& dir, int excluded_robot);

/// Odometry and measurement noise fitted against Vicon (docs/datasets.md, "MRCLAM noise
/// calibration"), and what the fit used.
struct MrclamNoise {
  double velocity_noise_density = 0.0;   ///< q_v (m^2/s)
  double turn_rate_noise_density = 0.0;  ///< q_w (rad^2/s)
  double sigma_range = 0.0;              ///< m
  double sigma_bearing = 0.0;            ///< rad
  std::vector<int> robots;               ///< the robots the fit used
  double window_s = 0.0;                 ///< the odometry windows' length (s)
  int windows = 0;                       ///< windows with Vicon throughout, before outliers
  int windows_vicon_gap = 0;             ///< windows dropped for a Vicon gap
  int velocity_windows_rejected = 0;     ///< outliers of the v residual (of `windows`)
  int turn_rate_windows_rejected = 0;    ///< outliers of the w residual (of `windows`)
  int measurements = 0;                  ///< landmark sightings with Vicon, before outliers
  int measurements_vicon_gap = 0;        ///< sightings dropped for a Vicon gap or no Vicon
  int range_rejected = 0;                ///< outliers of the range residual
  int bearing_rejected = 0;              ///< outliers of the bearing residual
  /// The same four figures with no residual rejected (SOURCE.md's figures reject none).
  double velocity_noise_density_untrimmed = 0.0, turn_rate_noise_density_untrimmed = 0.0;
  double sigma_range_untrimmed = 0.0, sigma_bearing_untrimmed = 0.0;
};

/// The Vicon sample spacing (s) above which the fit treats the track as having a gap.
inline constexpr double kMaxViconGap = 0.1;
/// The fit rejects a residual more than this many robust sigmas (1.4826 MAD) from the median.
inline constexpr double kNoiseOutlierSigmas = 5.0;

/// Fits the noise of MrclamOptions on every robot of `dir` except `excluded_robot` that has a
/// ground-truth file; never reads the excluded robot's files.
///   * Odometry: consecutive 1 s windows as in fitOdometryScale, without those in which two
///     consecutive Vicon samples are more than kMaxViconGap apart. Per window, the residual of
///     the Vicon forward displacement against the integrated commanded v times scale.v_scale,
///     and of the wrapped Vicon heading change against the integrated w times scale.w_scale;
///     q = mean(residual^2) / window length over the windows that are not outliers.
///   * Measurements: every landmark sighting (of a subject in the survey) against the range and
///     bearing predicted from the Vicon pose interpolated at its time and the surveyed position,
///     without sightings outside the track or between samples more than kMaxViconGap apart;
///     sigma = RMS of the residuals that are not outliers.
/// Outliers: residuals more than kNoiseOutlierSigmas robust sigmas (1.4826 times the median
/// absolute deviation) from the median, each quantity on its own (none when the MAD is 0).
/// Throws core::InputError if no other robot has ground truth with odometry and sightings.
MrclamNoise fitMrclamNoise(const std::string& dir, int excluded_robot, const OdometryScale& scale);

/// START resected from the KNOWN landmarks' first sightings (docs/datasets.md, "START without
/// Vicon").
struct StartResection {
  core::Pose2 start = core::Pose2::Zero();  ///< pose 0 in the survey frame
  int sightings = 0;                        ///< KNOWN sightings in the fit
  std::vector<int> subjects;                ///< the distinct KNOWN landmarks among them
  double window_s = 0.0;                    ///< from the first step to the last sighting used
  double rms_m = 0.0;                       ///< RMS of the fitted sightings' misfit
};

/// Dead-reckons `rec` from (0, 0, 0) with its own motion model up to the first step at least
/// min_window_s after the first at which two distinct KNOWN landmarks have been seen, places every
/// KNOWN sighting up to there in pose 0's frame (the measurement model's inverse), and fits the
/// rigid SE(2) transform that maps those points onto the landmarks' known positions (least squares,
/// closed form): that transform is pose 0 in the survey frame. Ignores rec.start and rec.truth.
/// Throws core::InputError (line 0) if fewer than two distinct KNOWN landmarks are ever seen or the
/// model is not invertible.
StartResection resectStart(const core::Recording& rec, double min_window_s);

/// What the loader read and what it dropped.
struct MrclamReport {
  int odometry_rows = 0;
  int odometry_rows_merged = 0;  ///< rows sharing their time with the next row (the later wins)
  int measurement_rows = 0;
  int landmark_sightings = 0;  ///< kept as observations (within the kept poses)
  int robot_sightings_dropped = 0;
  int unknown_barcodes_dropped = 0;
  int outside_odometry_dropped =
      0;  ///< measurements before the first / after the last odometry row
  int measurement_poses_inserted = 0;  ///< poses added at measurement times between odometry rows
  int gap_poses_inserted = 0;          ///< poses added by max_pose_gap
  bool has_truth = false;
  int truth_rows = 0;
  int truth_steps_clamped = 0;  ///< steps outside the Vicon time span (held at the end sample)
  /// How START was set: "vicon", "resection" or "origin"; with "resection", the fit.
  std::string start = "origin";
  StartResection resection;
};

/// Loads robot options.robot of the dataset in `dir`. Throws core::InputError "file:line: ..." on
/// malformed rows (field counts, non-finite numbers, decreasing times, ids out of range,
/// duplicate barcodes or landmarks, non-positive ranges), on a missing required file and on
/// invalid options (line 0).
core::Recording loadMrclam(const std::string& dir, const MrclamOptions& options = {},
                           MrclamReport* report = nullptr);

}  // namespace ocslam::io
