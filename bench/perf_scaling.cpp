#include "perf_scaling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ocslam/core/cpu_clock.h"
#include "perf_common.h"

namespace ocslam::perf {
namespace {

/// Calls per batch so that a batch takes about `batch_s`, from a calibration of `probe` calls.
int batchCount(double per_call_s, double batch_s, int lo, int hi) {
  const double c = per_call_s > 0 ? batch_s / per_call_s : hi;
  return static_cast<int>(std::max<double>(lo, std::min<double>(hi, c)));
}

}  // namespace

std::vector<ScalingPoint> runScaling(const Options& opt) {
  std::vector<ScalingPoint> out;
  const std::vector<std::string>& names = perf::constantSizeEstimators();
  double full_spent = 0, last_full_setup = 0;
  int last_full_M = 0;
  bool full_stopped = false;
  for (int M : opt.landmarks) {
    ScalingPoint pt;
    pt.M = M;
    pt.n = 3 + 2 * M;
    const core::Recording rec = perf::scalingRecording(M);
    std::map<std::string, std::vector<double>> prop, upd;
    std::vector<double> bnd;
    perf::DowndateBound bound(pt.n);
    for (int r = 0; r < opt.scaling_rounds; ++r) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string& name = names[(i + r) % names.size()];
        {
          auto est = perf::preparedEstimator(name, rec);
          const double probe = perf::timePropagations(*est, rec, 20);
          prop[name].push_back(
              perf::timePropagations(*est, rec, batchCount(probe, opt.batch_s, 20, 200000)));
        }
        {
          auto est = perf::preparedEstimator(name, rec);
          const double probe = perf::timeUpdates(*est, rec, 4);
          upd[name].push_back(
              perf::timeUpdates(*est, rec, batchCount(probe, opt.batch_s, 4, 100000)));
        }
      }
      bound.once(pt.n);
      const double t0 = core::threadCpuSeconds();
      bound.once(pt.n);
      const double probe = core::threadCpuSeconds() - t0;
      const int count = batchCount(probe, opt.batch_s, 4, 100000);
      bnd.push_back(bound.run(std::vector<int>(count, pt.n)) / count);
    }
    for (const std::string& name : names) {
      pt.prop_s[name] = perf::median(prop[name]);
      pt.upd_s[name] = perf::median(upd[name]);
    }
    pt.bound_s = perf::median(bnd);

    // The full-state UKF, once, while its budget lasts: its set-up (M cubic initialisations)
    // grows like M^4, so the next M's is predicted from the last one before it is started.
    if (!full_stopped) {
      const double remaining = opt.full_budget_s - full_spent;
      const double predicted =
          last_full_M > 0 ? last_full_setup * std::pow(double(M) / last_full_M, 4.0) : 0.0;
      if (predicted * 1.5 > remaining) {
        full_stopped = true;
      } else {
        const double w0 = perf::wallSeconds();
        const double c0 = core::threadCpuSeconds();
        auto est = perf::preparedEstimator("full-ukf", rec);
        pt.full_setup_s = core::threadCpuSeconds() - c0;
        const double probe_p = perf::timePropagations(*est, rec, 1);
        pt.prop_s["full-ukf"] = std::min(
            probe_p, perf::timePropagations(*est, rec, batchCount(probe_p, opt.batch_s, 1, 1000)));
        auto est2 = perf::preparedEstimator("full-ukf", rec);
        const double probe_u = perf::timeUpdates(*est2, rec, 1);
        pt.upd_s["full-ukf"] = std::min(
            probe_u, perf::timeUpdates(*est2, rec, batchCount(probe_u, opt.batch_s, 1, 1000)));
        pt.full = true;
        full_spent += perf::wallSeconds() - w0;
        last_full_setup = perf::wallSeconds() - w0;
        last_full_M = M;
      }
    }
    out.push_back(pt);
    std::fprintf(stderr, "scaling: M = %d done\n", M);
  }
  return out;
}

void printScaling(const std::vector<ScalingPoint>& pts, const Options& opt) {
  std::vector<std::string> names = perf::constantSizeEstimators();
  names.push_back("full-ukf");
  std::printf(
      "\n== 2. Scaling: synthetic states with M landmarks (n = 3 + 2M), range-bearing, "
      "unicycle odometry\n");
  std::printf(
      "   thread CPU time per call, median of %d interleaved rounds (full-ukf: one run, "
      "%.0f s budget)\n",
      opt.scaling_rounds, opt.full_budget_s);
  for (int kind = 0; kind < 2; ++kind) {
    std::printf("\n   %s [us]\n   %5s %5s", kind == 0 ? "per update" : "per propagation", "M", "n");
    for (const auto& name : names) std::printf(" %10s", name.c_str());
    if (kind == 0) std::printf(" %10s %9s", "rank-2", "ekf/rank2");
    std::printf(" %10s\n", "full/std-ukf");
    for (const ScalingPoint& p : pts) {
      const auto& m = kind == 0 ? p.upd_s : p.prop_s;
      std::printf("   %5d %5d", p.M, p.n);
      for (const auto& name : names) {
        if (m.count(name))
          std::printf(" %10.2f", 1e6 * m.at(name));
        else
          std::printf(" %10s", "-");
      }
      if (kind == 0) std::printf(" %10.2f %9.2f", 1e6 * p.bound_s, m.at("std-ekf") / p.bound_s);
      if (m.count("full-ukf"))
        std::printf(" %10.1f\n", m.at("full-ukf") / m.at("std-ukf"));
      else
        std::printf(" %10s\n", "-");
    }
    std::printf("   %11s", "exponent");
    for (const auto& name : names) {
      std::vector<double> x, y;
      for (const ScalingPoint& p : pts) {
        const auto& m = kind == 0 ? p.upd_s : p.prop_s;
        if (!m.count(name)) continue;
        x.push_back(p.n);
        y.push_back(m.at(name));
      }
      if (x.size() >= 2)
        std::printf(" %10.2f", perf::logLogSlope(x, y));
      else
        std::printf(" %10s", "-");
    }
    if (kind == 0) {
      std::vector<double> x, y;
      for (const ScalingPoint& p : pts) {
        x.push_back(p.n);
        y.push_back(p.bound_s);
      }
      std::printf(" %10.2f", perf::logLogSlope(x, y));
    }
    std::printf("   (least-squares slope of log time against log n)\n");
  }
  for (const ScalingPoint& p : pts)
    if (p.full)
      std::printf("   full-ukf set-up at M = %d (M cubic initialisations): %.2f s\n", p.M,
                  p.full_setup_s);
  if (!pts.empty() && !pts.back().full) {
    for (const ScalingPoint& p : pts)
      if (!p.full) {
        std::printf(
            "   full-ukf not run from M = %d: its predicted set-up exceeds the rest of its "
            "%.0f s budget (--full-ukf-budget)\n",
            p.M, opt.full_budget_s);
        break;
      }
  }
}

}  // namespace ocslam::perf
