#pragma once
// Loader for the raw Victoria Park log (J. Guivant, E. Nebot, ACFR;
// shared/datasets/victoria_park_raw/SOURCE.md), from its plain-text copies in `dir`:
//
//   vp_odometry.txt       time speed steering                 (40 Hz, rear-left encoder speed)
//   vp_laser_trees.txt    time n r1 a1 d1 ... rn an dn        (one row per laser frame)
//   vp_gps.txt            time x y                            (5 Hz, with gaps and spikes)
//
// loadVictoriaParkRaw returns the samples as they are (laser angles turned into vehicle-frame
// bearings); toRecording turns them into a Recording with motion = AckermannModel and
// measurement = RangeBearingModel, one step per laser frame (see toRecording). The tree
// detections carry no correspondences (landmark_id = -1); GPS stays in VictoriaRawData and is
// never put into Recording::truth (it gives no heading, has gaps and gross spikes).

#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/recording.h"
#include "ocslam/models/ackermann_model.h"

namespace ocslam::io {

struct VictoriaOdometrySample {
  double t = 0.0;         ///< s
  double speed = 0.0;     ///< ve, m/s, at the rear-left wheel encoder
  double steering = 0.0;  ///< alpha, rad, front wheels, positive left
};

struct VictoriaTreeDetection {
  double range = 0.0;     ///< m
  double bearing = 0.0;   ///< rad, vehicle frame (x forward, positive left) = laser angle - pi/2
  double diameter = 0.0;  ///< m
};

struct VictoriaLaserScan {
  double t = 0.0;  ///< s
  int line = 0;    ///< row in vp_laser_trees.txt
  std::vector<VictoriaTreeDetection> detections;
};

struct VictoriaGpsFix {
  double t = 0.0;  ///< s
  double x = 0.0;  ///< m, east (Lo_m)
  double y = 0.0;  ///< m, north (La_m)
};

struct VictoriaRawData {
  std::string dir;
  std::vector<VictoriaOdometrySample> odometry;
  std::vector<VictoriaLaserScan> scans;
  std::vector<VictoriaGpsFix> gps;

  std::size_t detectionCount() const;
};

struct VictoriaRawOptions {
  /// Keep only the first max_scans laser frames (-1: all); odometry and GPS are read whole.
  int max_scans = -1;

  /// Car geometry (a = 3.78 m from the rear axle; info.txt's 0.95 m is from the front axle).
  models::AckermannModel::Parameters car;

  /// Odometry noise as white noise on each 40 Hz sample (the settings under which a plain
  /// EKF-SLAM on this log behaves sensibly, SOURCE.md "Notes for use"). A laser-frame step of
  /// length dt averages dt / odometry_sample_period samples, so its control noise is
  /// Q = diag(sigma_speed^2, sigma_steering^2) * odometry_sample_period / dt (the same
  /// integrated noise as per-sample propagation). odometry_sample_period = 0: Q is used as is.
  double sigma_speed = 0.5;                         ///< m/s
  double sigma_steering = 2.0 * core::kPi / 180.0;  ///< rad
  double odometry_sample_period = 0.025;            ///< s

  /// Tree measurement noise (SOURCE.md "Notes for use").
  double sigma_range = 1.0;                        ///< m
  double sigma_bearing = 3.0 * core::kPi / 180.0;  ///< rad

  /// Detections kept by toRecording: min_range < r < max_range and
  /// min_diameter <= d <= max_diameter (SOURCE.md "Notes for use": 1-30 m, 0.05-1.0 m).
  double min_range = 1.0;
  double max_range = 30.0;
  double min_diameter = 0.05;
  double max_diameter = 1.0;

  /// Start pose: the first GPS fix as (x, y) and this heading (not in the data; published
  /// loaders use 35.5-37 deg). The start defines the estimate's frame, so its prior is tight.
  double start_heading = 36.0 * core::kPi / 180.0;
  double start_sigma_xy = 1e-3;   ///< m
  double start_sigma_phi = 1e-3;  ///< rad
};

/// Reads the three text files. Throws core::InputError "file:line: ..." on wrong field counts,
/// non-finite numbers, times that do not increase, detection counts that do not match the row,
/// laser angles outside [0, pi], non-positive ranges, negative diameters, |steering| >= pi/2 and
/// files without data rows.
VictoriaRawData loadVictoriaParkRaw(const std::string& dir, const VictoriaRawOptions& options = {});

/// One step per laser frame k at t_k. The odometry between t_k and t_{k+1} becomes ONE Ackermann
/// propagation: the step's control is the time average of the sample-and-hold (ve, alpha) signal
/// over [t_k, t_{k+1}] (each sample holds until the next; before the first sample the first one
/// holds) and dt = t_{k+1} - t_k, about 0.214 s, i.e. 8-9 odometry samples. This approximates
/// the per-sample integration (the model is nonlinear in alpha and speed and steering change
/// within a frame); over the whole log the dead-reckoned paths agree to a small fraction of a
/// percent (tests/dataset_loaders_test.cpp). Observations: z = (range, bearing), R =
/// diag(sigma_range^2, sigma_bearing^2), landmark_id = -1, filtered by range and diameter.
core::Recording toRecording(const VictoriaRawData& data, const VictoriaRawOptions& options = {});

}  // namespace ocslam::io
