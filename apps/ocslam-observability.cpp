// ocslam-observability: builds the observability matrix (54) from each estimator's own
// Jacobians (analytic or inferred) over a run and prints, at chosen steps, the dimension of its
// numerical nullspace, the singular values that decide it and, when the recording has TRUTH,
// the largest principal angle between that nullspace and the true one (span of N at the true
// state, docs/oc-ekf.md).

#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/estimators/estimator_factory.h"
#include "ocslam/eval/observability.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/dataset.h"
#include "ocslam/replay/replay_engine.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-observability", [&]() -> int {
    std::string input, format = "auto", filters, csv_path;
    int every = 0, max_poses = -1;
    double tolerance = 1e-9;
    po::options_description desc(
        "ocslam-observability: nullspace of each estimator's observability matrix (54)\n\n"
        "Usage: ocslam-observability --input FILE [--filters LIST] [--every K] [--csv OUT]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")("input,i", po::value(&input),
                                                    "recording (file or dataset folder)")(
        "format", po::value(&format)->default_value("auto"),
        "corner-log | victoria-isam | mrclam | auto")(
        "filters,f",
        po::value(&filters)->default_value("ideal-ekf,std-ekf,fej-ekf,oc-ekf,std-ukf,oc-ukf"),
        "estimators (full-ukf logs no Jacobians)")(
        "every", po::value(&every)->default_value(0),
        "also report at every K-th step (0: only the last step)")(
        "tolerance", po::value(&tolerance)->default_value(1e-9),
        "singular values below tolerance x the largest count as zero")(
        "max-poses", po::value(&max_poses), "keep only the first N poses")(
        "csv", po::value(&csv_path),
        "write step,estimator,nullspace_dim,sigma_min..., angle_to_true_rad as CSV");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (input.empty()) throw app::UsageError("--input is required");
    io::registerInputPath(input);
    io::DatasetOptions opt;
    if (max_poses > 0) {
      opt.victoria_graph.max_poses = max_poses;
      opt.mrclam.max_poses = max_poses;
    }
    const io::DatasetFormat fmt =
        format == "auto" ? io::detectDatasetFormat(input) : io::datasetFormatFromName(format);
    core::Recording rec = io::loadDataset(input, fmt, opt).recording;
    if (max_poses > 0 && rec.steps.size() > static_cast<std::size_t>(max_poses)) {
      rec.steps.resize(max_poses);
      if (!rec.truth.empty()) rec.truth.resize(max_poses);
    }
    const auto names = estimators::parseEstimatorList(filters, rec.hasTruth());
    const int last = static_cast<int>(rec.steps.size()) - 1;
    std::vector<int> steps;
    if (every > 0)
      for (int k = every; k < last; k += every) steps.push_back(k);
    steps.push_back(last);

    std::string csv =
        "step,estimator,nullspace_dim,sigma_4th_smallest,sigma_3rd_smallest,"
        "sigma_2nd_smallest,sigma_smallest,angle_to_true_rad\n";
    std::printf("%-10s %8s %6s  %-44s %s\n", "estimator", "step", "null",
                "smallest relative singular values", "angle to true (rad)");
    for (const std::string& name : names) {
      if (name == "full-ukf") continue;
      estimators::EstimatorOptions eo;
      eo.log_jacobians = true;
      auto est = estimators::makeEstimator(name, eo);
      // Landmark count per step: the state size when the matrix is cut at that step.
      std::vector<int> landmarks_at(rec.steps.size(), 0);
      std::vector<Eigen::VectorXd> true_state_at(rec.steps.size());
      replay::replay(rec, *est, [&](int k, const estimators::SlamState& s) {
        landmarks_at[k] = s.landmarkCount();
        if (rec.hasTruth() && std::find(steps.begin(), steps.end(), k) != steps.end()) {
          // M N = 0 for N at the start of the interval k_o (the first logged measurement): the
          // true robot pose at k_o and the true landmark positions.
          int k0 = 0;
          for (const auto& r : est->jacobianLog())
            if (!r.propagation) {
              k0 = r.step;
              break;
            }
          Eigen::VectorXd x(s.dim());
          x.head<3>() = rec.truth[k0];
          for (int slot = 0; slot < s.landmarkCount(); ++slot)
            x.segment<2>(estimators::SlamState::index(slot)) = rec.truth_landmarks.at(s.idAt(slot));
          true_state_at[k] = x;
        }
      });
      for (int k : steps) {
        const Eigen::MatrixXd M = eval::observabilityMatrix(est->jacobianLog(), landmarks_at[k], k);
        if (M.rows() == 0) continue;
        const eval::NullspaceAnalysis a = eval::analyzeNullspace(M, tolerance);
        const Eigen::VectorXd& sv = a.singular_values;
        const int n = static_cast<int>(sv.size());
        double angle = -1;
        if (true_state_at[k].size() == M.cols() && a.dimension == 3)
          angle = eval::subspaceAngle(a.nullspace, eval::trueNullspace(true_state_at[k]));
        char buf[256];
        std::snprintf(buf, sizeof buf, "%.2e %.2e %.2e %.2e", sv(std::max(0, n - 4)) / sv(0),
                      sv(std::max(0, n - 3)) / sv(0), sv(std::max(0, n - 2)) / sv(0),
                      sv(n - 1) / sv(0));
        std::printf("%-10s %8d %6d  %-44s %s\n", name.c_str(), k, a.dimension, buf,
                    angle >= 0 ? std::to_string(angle).c_str() : "-");
        char row[512];
        std::snprintf(row, sizeof row, "%d,%s,%d,%.6g,%.6g,%.6g,%.6g,%s\n", k, name.c_str(),
                      a.dimension, sv(std::max(0, n - 4)) / sv(0), sv(std::max(0, n - 3)) / sv(0),
                      sv(std::max(0, n - 2)) / sv(0), sv(n - 1) / sv(0),
                      angle >= 0 ? std::to_string(angle).c_str() : "");
        csv += row;
      }
    }
    if (!csv_path.empty()) io::writeFileAtomically(csv_path, csv);
    return app::kExitOk;
  });
}
