// ocslam-observability: builds the observability matrix (54) from each estimator's own
// Jacobians (analytic or inferred) over a run and prints, at chosen steps, the dimension of its
// numerical nullspace, the singular values that decide it and, when the recording has TRUTH,
// the largest principal angle between that nullspace and the true one (span of N at the true
// state, docs/oc-ekf.md). Results also as CSV and JSON (docs/observability.md); the plot is
// tools/plot_observability.py.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/eval/observability.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/dataset.h"
#include "ocslam/replay/replay_engine.h"

namespace po = boost::program_options;
using namespace ocslam;

namespace {

/// "10,50,200" -> {10, 50, 200}; throws app::UsageError on anything else.
std::vector<int> parseSteps(const std::string& list) {
  std::string s = list;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::vector<int> out;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    int k = -1;
    try {
      k = std::stoi(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || k < 0)
      throw app::UsageError("--steps: '" + tok + "' is not a step index (integer >= 0)");
    out.push_back(k);
  }
  return out;
}

/// Estimators whose Jacobian log (54) is empty: the full-state UKF (no per-block Jacobians) and
/// the smoother (it relinearises every factor at each re-solve; docs/observability.md).
bool logsJacobians(const std::string& name) { return name != "full-ukf" && name != "isam-like"; }

}  // namespace

int main(int argc, char** argv) {
  return app::runMain("ocslam-observability", [&]() -> int {
    std::string input, format = "auto", filters, csv_path, json_path, steps_list;
    int every = 0, max_poses = -1;
    double tolerance = 1e-9;
    po::options_description desc(
        "ocslam-observability: nullspace of each estimator's observability matrix (54)\n\n"
        "Usage: ocslam-observability --input FILE [--filters LIST] [--steps LIST | --every K]\n"
        "                            [--csv OUT] [--json OUT]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")("input,i", po::value(&input),
                                                    "recording (file or dataset folder)")(
        "format", po::value(&format)->default_value("auto"),
        "corner-log | victoria-isam | mrclam | auto")(
        "filters,f",
        po::value(&filters)->default_value("ideal-ekf,std-ekf,fej-ekf,oc-ekf,std-ukf,oc-ukf"),
        "estimators (full-ukf and isam-like log no Jacobians and are skipped)")(
        "steps", po::value(&steps_list), "report at these steps (comma-separated pose indices)")(
        "every", po::value(&every)->default_value(0),
        "also report at every K-th step (0: only the last step)")(
        "tolerance", po::value(&tolerance)->default_value(1e-9),
        "singular values below tolerance x the largest count as zero")(
        "max-poses", po::value(&max_poses), "keep only the first N poses")(
        "csv", po::value(&csv_path),
        "write step,estimator,nullspace_dim,the four smallest relative singular values,"
        "angle_to_true_rad,weakest3_angle_to_true_rad as CSV")(
        "json", po::value(&json_path), "write the same (and the six smallest) as JSON");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (input.empty()) throw app::UsageError("--input is required");
    if (every < 0) throw app::UsageError("--every must be >= 0");
    if (!(tolerance > 0.0 && tolerance < 1.0))
      throw app::UsageError("--tolerance must be in (0, 1)");
    if (vm.count("max-poses") && max_poses < 1) throw app::UsageError("--max-poses must be >= 1");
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
    const auto names = registry::parseEstimatorList(filters, rec.hasTruth());
    const int last = static_cast<int>(rec.steps.size()) - 1;
    std::vector<int> steps = parseSteps(steps_list);
    for (int k : steps)
      if (k > last)
        throw app::UsageError("--steps: step " + std::to_string(k) + " is beyond the last (" +
                              std::to_string(last) + ")");
    if (every > 0)
      for (int k = every; k < last; k += every) steps.push_back(k);
    if (steps.empty() || every > 0) steps.push_back(last);
    std::sort(steps.begin(), steps.end());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());

    std::string csv =
        "step,estimator,nullspace_dim,sigma_4th_smallest,sigma_3rd_smallest,"
        "sigma_2nd_smallest,sigma_smallest,angle_to_true_rad,weakest3_angle_to_true_rad\n";
    nlohmann::json rows = nlohmann::json::array();
    std::printf("%-10s %8s %6s  %-44s %-12s %s\n", "estimator", "step", "null",
                "smallest relative singular values", "angle (rad)", "weakest-3 angle");
    for (const std::string& name : names) {
      if (!logsJacobians(name)) {
        spdlog::warn("{} logs no Jacobians for (54); skipped (docs/observability.md)", name);
        continue;
      }
      spdlog::info("running {} ...", name);
      estimators::EstimatorOptions eo;
      eo.log_jacobians = true;
      auto est = registry::makeEstimator(name, eo);
      // Landmark count per step: the state size when the matrix is cut at that step.
      std::vector<int> landmarks_at(rec.steps.size(), 0);
      std::vector<Eigen::VectorXd> true_state_at(rec.steps.size());
      replay::replay(rec, *est, [&](int k, const estimators::SlamState& s) {
        landmarks_at[k] = s.landmarkCount();
        if (rec.hasTruth() && std::binary_search(steps.begin(), steps.end(), k)) {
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
          bool all_known = true;
          for (int slot = 0; slot < s.landmarkCount(); ++slot) {
            const auto it = rec.truth_landmarks.find(s.idAt(slot));
            if (it == rec.truth_landmarks.end()) {
              all_known = false;
              break;
            }
            x.segment<2>(estimators::SlamState::index(slot)) = it->second;
          }
          if (all_known) true_state_at[k] = x;
        }
      });
      for (int k : steps) {
        const Eigen::MatrixXd M = eval::observabilityMatrix(est->jacobianLog(), landmarks_at[k], k);
        if (M.rows() == 0) continue;
        const eval::NullspaceAnalysis a = eval::analyzeNullspace(M, tolerance);
        const Eigen::VectorXd& sv = a.singular_values;
        const int n = static_cast<int>(sv.size());
        auto rel = [&](int i) { return sv(std::max(0, n - i)) / sv(0); };  // i-th smallest
        const bool truth = true_state_at[k].size() == M.cols();
        double angle = -1, weakest_angle = -1;
        if (truth) {
          const Eigen::MatrixXd N = eval::trueNullspace(true_state_at[k]);
          if (a.dimension == 3) angle = eval::subspaceAngle(a.nullspace, N);
          if (a.weakest.cols() == 3) weakest_angle = eval::subspaceAngle(a.weakest, N);
        }
        auto fmt_angle = [](double v, const char* none) {
          char b[32];
          std::snprintf(b, sizeof b, "%.6g", v);
          return v >= 0 ? std::string(b) : std::string(none);
        };
        char buf[256];
        std::snprintf(buf, sizeof buf, "%.2e %.2e %.2e %.2e", rel(4), rel(3), rel(2), rel(1));
        std::printf("%-10s %8d %6d  %-44s %-12s %s\n", name.c_str(), k, a.dimension, buf,
                    fmt_angle(angle, "-").c_str(), fmt_angle(weakest_angle, "-").c_str());
        char row[512];
        std::snprintf(row, sizeof row, "%d,%s,%d,%.6g,%.6g,%.6g,%.6g,%s,%s\n", k, name.c_str(),
                      a.dimension, rel(4), rel(3), rel(2), rel(1), fmt_angle(angle, "").c_str(),
                      fmt_angle(weakest_angle, "").c_str());
        csv += row;
        nlohmann::json j;
        j["step"] = k;
        j["estimator"] = name;
        j["state_dim"] = n;
        j["nullspace_dim"] = a.dimension;
        j["relative_tolerance"] = tolerance;
        nlohmann::json smallest = nlohmann::json::array();
        for (int i = 1; i <= std::min(6, n); ++i) smallest.push_back(rel(i));
        j["smallest_relative_singular_values"] = smallest;  // smallest first
        j["largest_singular_value"] = sv(0);
        j["angle_to_true_rad"] = angle >= 0 ? nlohmann::json(angle) : nlohmann::json(nullptr);
        j["weakest3_angle_to_true_rad"] =
            weakest_angle >= 0 ? nlohmann::json(weakest_angle) : nlohmann::json(nullptr);
        rows.push_back(j);
      }
    }
    if (!csv_path.empty()) io::writeFileAtomically(csv_path, csv);
    if (!json_path.empty()) {
      nlohmann::json j;
      j["input"] = input;
      j["poses"] = rec.steps.size();
      j["has_truth"] = rec.hasTruth();
      j["rows"] = rows;
      io::writeFileAtomically(json_path, j.dump(2) + "\n");
    }
    return app::kExitOk;
  });
}
