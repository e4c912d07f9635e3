"""The names every part of the report shares: estimators, their labels, the JSON keys the apps
write (docs/outputs.md), the paper's tables and the metric rows."""

import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MARKER = ".ocslam-report"  # marks a folder this tool wrote (and may replace)

# The order of the paper's tables; the report's columns follow it.
ORDER = ["ideal-ekf", "std-ekf", "fej-ekf", "oc-ekf", "std-ukf", "oc-ukf", "full-ukf", "isam-like",
         "isam-1.6"]
LABEL = {"ideal-ekf": "Ideal-EKF", "std-ekf": "Std-EKF", "fej-ekf": "FEJ-EKF",
         "oc-ekf": "OC-EKF", "std-ukf": "Std-UKF", "oc-ukf": "OC-UKF", "full-ukf": "full-UKF",
         "isam-like": "isam-like", "isam-1.6": "iSAM 1.6"}

# The paper's Tables I-IV (facts from the paper; its iSAM column is iSAM 1.6 with the standard
# parameters, which ocslam's isam-1.6 estimator reproduces: docs/estimators.md).
PAPER = {
    "table1": {
        "ideal-ekf": [0.6297, 0.0648, 3.1284, 0.6071, 2.1569],
        "std-ekf": [1.2664, 0.1070, 20.6195, 1.2552, 19.5556],
        "oc-ekf": [0.6771, 0.0696, 4.6896, 0.6539, 4.6150],
        "std-ukf": [1.1002, 0.0954, 14.8696, 1.0890, 13.7205],
        "oc-ukf": [0.6635, 0.0680, 3.9305, 0.6325, 2.8303],
        "isam-1.6": [0.7587, 0.0760, 4.2649, 0.7732, 10.1408],
    },
    "table2": {
        "ideal-ekf": [0.0427, 0.0045, 2.6054, 0.1066, 1.8964],
        "std-ekf": [0.1132, 0.0130, 12.6715, 0.1770, 12.7627],
        "oc-ekf": [0.0529, 0.0055, 4.4730, 0.1305, 12.6085],
        "std-ukf": [0.0707, 0.0075, 4.8453, 0.1630, 6.1927],
        "oc-ukf": [0.0455, 0.0043, 2.6917, 0.1471, 4.3216],
    },
    "table3": {  # + total CPU time (s) on the paper's 2.53 GHz i5
        "std-ekf": [0.7323, 0.0512, 6.0939, 0.9929, 7.3180, 304.761],
        "oc-ekf": [0.5896, 0.0392, 3.4575, 0.8438, 6.0354, 304.251],
        "std-ukf": [0.7268, 0.0508, 6.0307, 0.9894, 7.2928, 306.689],
        "oc-ukf": [0.5384, 0.0349, 4.5442, 0.8183, 7.0123, 307.930],
        "isam-1.6": [0.6108, 0.0388, 9.1270, 0.6528, 9.6627, 350.379],
    },
    "table4": {  # robot position RMSE against GPS (m), total CPU time (s)
        "isam-1.6": [4.2111, 31.5482],
        "oc-ekf": [5.9069, 35.6811],
        "oc-ukf": [3.8084, 34.6138],
    },
}
METRICS = [("robot_position_rmse_m", "Robot position RMSE (m)", 3),
           ("robot_heading_rmse_rad", "Robot heading RMSE (rad)", 3),
           ("robot_pose_nees", "Robot pose NEES", 3),
           ("landmark_position_rmse_m", "Landmark position RMSE (m)", 3),
           ("landmark_position_nees", "Landmark position NEES", 3),
           # The estimator's own predicted sigmas (docs/outputs.md); the paper has none.
           ("robot_position_sigma_m", "Robot position sigma, predicted (m)", 3),
           ("robot_heading_sigma_rad", "Robot heading sigma, predicted (rad)", 3)]
PAPER_ROWS = 5  # the METRICS rows the paper's tables have


# The JSON keys of the apps' results that the report reads (docs/outputs.md).
FILTERS, NAME, PER_RUN, FAILED, FAILURE = "filters", "name", "per_run", "failed", "failure"
POSITION_RMSE, HEADING_RMSE = "robot_position_rmse_m", "robot_heading_rmse_rad"
POSE_NEES, CPU = "robot_pose_nees", "cpu_time_s"
POSE_DIM = 3  # the robot pose's dimension: a consistent filter's expected pose NEES

# The estimators of the paper's filter claims; iSAM 1.6 as the paper ran it (the iSAM claims are
# decided against it), and ocslam's own smoother, whose rows stand beside them.
FILTERS_REALISABLE = ["std-ekf", "fej-ekf", "oc-ekf", "std-ukf", "oc-ukf"]
ISAM = "isam-1.6"
ISAM_LIKE = "isam-like"
# The keys of an estimator's "counters" that the report reads (docs/outputs.md): the CPU of its
# marginal covariances and of the data association, which the paper's iSAM timing leaves out.
COUNTERS, COVARIANCE_CPU, ASSOCIATION_CPU = "counters", "covariance_cpu_s", "association_cpu_s"
