// custom_estimator RECORDING: registers the example's InflatedNoiseEkf as "inflated-ekf" and
// replays RECORDING through it, std-ekf and oc-ukf with ocslam's replay-and-score entry point,
// printing the table ocslam-replay prints (docs/extending.md).

#include <ocslam/app/input.h>
#include <ocslam/eval/report.h>
#include <ocslam/registry/estimator_registry.h>
#include <ocslam/replay/evaluation.h>
#include <ocslam/replay/reference_selection.h>

#include <exception>
#include <iostream>
#include <memory>

#include "inflated_noise_ekf.h"

int main(int argc, char** argv) {
  using namespace ocslam;
  if (argc != 2) {
    std::cerr << "usage: custom_estimator RECORDING (a corner log, a graph, an MRCLAM folder)\n";
    return 2;
  }
  try {
    registry::EstimatorDescriptor d;
    d.name = "inflated-ekf";
    d.description = "standard EKF with every control sigma doubled (the example's estimator)";
    d.make = [](const estimators::EstimatorOptions& o) {
      return std::make_unique<example::InflatedNoiseEkf>(2.0, o);
    };
    d.constant_size = true;
    registry::registerEstimator(d);

    app::InputOptions input;
    input.path = argv[1];
    const io::Dataset data = app::loadInput(input, app::inputFormat(input));
    const auto reference = replay::selectReference(data, {});
    replay::EvaluationOptions evaluation;
    evaluation.reference = reference ? &*reference : nullptr;
    std::vector<eval::EstimatorReport> rows;
    for (const char* name : {"std-ekf", "inflated-ekf", "oc-ukf"})
      rows.push_back(replay::runAndScore(data.recording, name, evaluation).report);
    std::cout << eval::formatTable("Replay of " + input.path, rows);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "custom_estimator: " << e.what() << "\n";
    return 2;
  }
}
