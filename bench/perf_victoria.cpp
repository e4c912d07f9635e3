#include "perf_victoria.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "ocslam/core/cpu_clock.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "perf_common.h"

namespace ocslam::perf {
namespace {

/// Cost of one CLOCK_THREAD_CPUTIME_ID read, in seconds (median of 5 batches).
double clockReadCost() {
  std::vector<double> v;
  for (int b = 0; b < 5; ++b) {
    const int n = 20000;
    const double t0 = perf::wallSeconds();
    double sink = 0;
    for (int i = 0; i < n; ++i) sink += core::threadCpuSeconds();
    v.push_back((perf::wallSeconds() - t0) / n + 0.0 * sink);
  }
  return perf::median(v);
}

}  // namespace

VictoriaResult runVictoria(const Options& opt) {
  VictoriaResult res;
  const double w0 = perf::wallSeconds();
  const core::Recording rec = io::loadVictoriaParkGraph(opt.dataset, {});
  res.load_wall_s = perf::wallSeconds() - w0;
  res.poses = rec.steps.size();
  res.landmarks = rec.landmarkCount();
  res.measurements = rec.measurementCount();
  const std::vector<std::string>& names = perf::constantSizeEstimators();

  // Warm-up, and the state size of every update (the same for every estimator: no gate).
  std::vector<int> dims;
  for (const std::string& name : names) {
    auto est = registry::makeEstimator(name, {});
    const perf::LoopRun run = perf::runLoop(rec, *est, true);
    if (dims.empty()) {
      dims = run.update_dims;
      res.updates = run.updates;
      res.initializations = run.initializations;
    } else if (run.update_dims != dims) {
      throw std::logic_error(name + ": a different update sequence than " + names[0]);
    }
  }
  for (int n : dims) res.max_n = std::max(res.max_n, n);
  perf::DowndateBound bound(res.max_n);

  std::map<std::string, std::vector<double>> loop, rep;
  std::vector<double> b, el, em, nul;
  auto null_est = perf::makeNullEstimator();
  for (int r = 0; r < opt.rounds; ++r) {
    // Rotate the order each round, so no estimator always runs after the same one.
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& name = names[(i + r) % names.size()];
      auto est = registry::makeEstimator(name, {});
      loop[name].push_back(perf::runLoop(rec, *est).cpu_s);
      rep[name].push_back(replay::replay(rec, *est).cpu_time_s);
    }
    b.push_back(bound.run(dims));
    el.push_back(bound.runEigenLowerOnly(dims));
    em.push_back(bound.runEigenWithMirror(dims));
    nul.push_back(replay::replay(rec, *null_est).cpu_time_s);
  }
  for (const std::string& name : names) {
    res.loop_s[name] = perf::median(loop[name]);
    res.replay_s[name] = perf::median(rep[name]);
  }
  res.bound_s = perf::median(b);
  res.eigen_lower_s = perf::median(el);
  res.eigen_mirror_s = perf::median(em);
  res.null_replay_s = perf::median(nul);
  res.clock_read_s = clockReadCost();
  res.ok = true;
  return res;
}

void printVictoria(const VictoriaResult& v, const MemoryReport& mem, const Options& opt) {
  std::printf(
      "\n== 1. Victoria Park iSAM graph: %zu poses, %zu landmarks, %zu observations "
      "(%d updates, %d initialisations, n up to %d)\n",
      v.poses, v.landmarks, v.measurements, v.updates, v.initializations, v.max_n);
  std::printf(
      "   estimator-loop thread CPU time, median of %d interleaved rounds; parsing (%.3f s "
      "wall) excluded\n",
      opt.rounds, v.load_wall_s);
  std::printf(
      "   loop: the replay() call sequence with one clock read at each end;"
      " replay(): ReplayResult::cpu_time_s\n\n");
  std::printf("   %-9s %9s %10s %9s %9s %9s %11s  %s\n", "estimator", "loop [s]", "replay [s]",
              "/std-ekf", "/bound", "-bound", "target", "met (replay)");
  const double ekf_loop = v.loop_s.at("std-ekf"), ekf_rep = v.replay_s.at("std-ekf");
  for (const auto& name : perf::constantSizeEstimators()) {
    const double l = v.loop_s.at(name), r = v.replay_s.at(name);
    const bool ekf = name.find("ekf") != std::string::npos;
    std::string target;
    bool ok = true;
    if (ekf) {
      target = "<= 0.10 s";
      ok = r <= 0.10;
    } else {
      target = name == "oc-ukf" ? "<= 0.15 s" : "";
      target += (target.empty() ? "" : ", ") + std::string("<= 1.2x");
      ok = r <= 1.2 * ekf_rep && (name != "oc-ukf" || r <= 0.15);
    }
    std::printf("   %-9s %9.4f %10.4f %9.3f %9.2f %9.4f %11s  %s\n", name.c_str(), l, r,
                l / ekf_loop, l / v.bound_s, l - v.bound_s, target.c_str(), met(ok));
  }
  if (mem.ok && mem.cpu.count("full-ukf")) {
    const std::string& st = mem.status.at("full-ukf");
    const double f = mem.cpu.at("full-ukf");
    if (st.rfind("done", 0) == 0) {
      std::printf(
          "   %-9s %9s %10.2f %9.1f %9.0f %9.2f  (one replay() in the memory child; "
          "%.0fx its std-ukf)\n",
          "full-ukf", "-", f, f / mem.cpu.at("std-ekf"), f / v.bound_s, f - v.bound_s,
          f / mem.cpu.at("std-ukf"));
    } else {
      std::printf("   %-9s did not finish within its %.0f s budget: %s of %zu steps\n", "full-ukf",
                  opt.vp_full_budget_s, st.c_str() + 8, v.poses);
    }
  } else if (!opt.vp_full) {
    std::printf("   full-ukf  not run (--no-vp-full-ukf)\n");
  }
  std::printf(
      "\n   lower bound: %d bare rank-2 downdates P -= W W^T at the real sizes, one pass "
      "over both triangles:   %.4f s\n",
      v.updates, v.bound_s);
  std::printf(
      "   reference:   Eigen lower-triangle rankUpdate alone (half the arithmetic, upper "
      "left stale):       %.4f s\n",
      v.eigen_lower_s);
  std::printf(
      "   reference:   Eigen lower rankUpdate + column mirror (the update before this "
      "work):                %.4f s\n",
      v.eigen_mirror_s);
  std::printf(
      "   ratios:      std-ukf / std-ekf %.3f (loop) %.3f (replay);  oc-ukf / std-ekf "
      "%.3f (loop) %.3f (replay)\n",
      v.loop_s.at("std-ukf") / ekf_loop, v.replay_s.at("std-ukf") / ekf_rep,
      v.loop_s.at("oc-ukf") / ekf_loop, v.replay_s.at("oc-ukf") / ekf_rep);
  std::printf(
      "   clock:       one CLOCK_THREAD_CPUTIME_ID read costs %.0f ns; replay() of an "
      "estimator that does nothing: %.4f s\n",
      1e9 * v.clock_read_s, v.null_replay_s);
  std::printf(
      "                (replay() reads the clock twice a step: %zu steps x 2 x %.0f ns = "
      "%.4f s of wall time)\n",
      v.poses, 1e9 * v.clock_read_s, 2.0 * v.poses * v.clock_read_s);
}

}  // namespace ocslam::perf
