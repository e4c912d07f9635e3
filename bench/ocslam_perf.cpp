// ocslam-perf: the dataset and scaling benchmarks side by side in one run, one table with ratios.
//
//   1. Victoria Park (iSAM graph): estimator-loop thread CPU time of every constant-size
//      estimator, median of interleaved rounds, beside the O(n^2) lower bound (the bare rank-2
//      covariance downdates at the state sizes of the real updates, timed in the same rounds),
//      each estimator's distance from it, the UKF / Std-EKF ratios, and what replay()'s per-step
//      clock reads add.
//   2. Scaling: synthetic states with M landmarks (n = 3 + 2M): time per propagation and per
//      update, fitted exponents against n, and the full-state UKF over the Std-UKF at every M
//      its time budget reaches.
//   3. Peak memory: a child process replays Victoria Park through every estimator (the
//      full-state UKF too, within its budget) and reports getrusage's ru_maxrss; its full-state
//      UKF time is the Victoria Park figure of that estimator.

#include <sys/wait.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <climits>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/output/version.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "perf_common.h"

namespace po = boost::program_options;
using namespace ocslam;

namespace {

struct Options {
  std::string dataset;
  int rounds = 7;
  int scaling_rounds = 3;
  std::vector<int> landmarks = {50, 100, 200, 400, 800, 1600};
  double batch_s = 0.04;
  double full_budget_s = 90.0;
  double vp_full_budget_s = 150.0;
  bool victoria = true, scaling = true, memory = true, vp_full = true;
  std::string json;  ///< --json FILE: the figures of the table, machine-readable
};

std::vector<int> parseIntList(const std::string& s) {
  std::vector<int> out;
  std::string t = s;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  int v;
  while (in >> v) {
    if (v <= 0) throw app::UsageError("landmark counts must be positive");
    out.push_back(v);
  }
  if (!in.eof() || out.empty()) throw app::UsageError("bad landmark list '" + s + "'");
  return out;
}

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

std::string self() {
  char buf[PATH_MAX];
  const ssize_t len = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (len <= 0) throw std::runtime_error("cannot find /proc/self/exe");
  buf[len] = 0;
  return buf;
}

// ---------------------------------------------------------------------------------------------
// 3. The memory child: a fresh process that replays every estimator, reporting on stdout.

int memoryChild(const Options& opt) {
  const double rss_start = perf::peakRssMiB();
  const core::Recording rec = io::loadVictoriaParkGraph(opt.dataset, {});
  std::printf("rss loaded %.2f %.2f\n", rss_start, perf::peakRssMiB());
  std::vector<std::string> names = perf::constantSizeEstimators();
  if (opt.vp_full) names.push_back("full-ukf");
  for (const std::string& name : names) {
    auto est = registry::makeEstimator(name, {});
    const double wall0 = perf::wallSeconds();
    const double budget = name == "full-ukf" ? opt.vp_full_budget_s : 1e30;
    struct OverBudget {
      int step;
    };
    try {
      const replay::ReplayResult r =
          replay::replay(rec, *est, [&](int k, const estimators::SlamState&) {
            if (perf::wallSeconds() - wall0 > budget) throw OverBudget{k};
          });
      std::printf("cpu %s %.6f done %zu\n", name.c_str(), r.cpu_time_s, rec.steps.size());
    } catch (const OverBudget& o) {
      std::printf("cpu %s %.6f stopped %d\n", name.c_str(), perf::wallSeconds() - wall0,
                  o.step + 1);
    }
    std::printf("rss %s %.2f\n", name.c_str(), perf::peakRssMiB());
    std::fflush(stdout);
  }
  return 0;
}

struct MemoryReport {
  bool ok = false;
  double rss_exec = 0, rss_loaded = 0;
  std::vector<std::pair<std::string, double>> rss_after;  // peak after each estimator
  std::map<std::string, double> cpu;
  std::map<std::string, std::string> status;  // "done N" or "stopped K"
};

MemoryReport runMemoryChild(const Options& opt) {
  std::ostringstream cmd;
  cmd << "'" << self() << "' --memory-child --dataset '" << opt.dataset << "'"
      << " --vp-full-ukf-budget " << opt.vp_full_budget_s
      << (opt.vp_full ? "" : " --no-vp-full-ukf");
  MemoryReport rep;
  FILE* p = ::popen(cmd.str().c_str(), "r");
  if (!p) return rep;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::istringstream in(line);
    std::string tag, name;
    in >> tag >> name;
    if (tag == "rss" && name == "loaded") {
      in >> rep.rss_exec >> rep.rss_loaded;
    } else if (tag == "rss") {
      double v = 0;
      in >> v;
      rep.rss_after.emplace_back(name, v);
    } else if (tag == "cpu") {
      double v = 0;
      std::string what;
      int steps = 0;
      in >> v >> what >> steps;
      rep.cpu[name] = v;
      rep.status[name] = what + " " + std::to_string(steps);
    }
  }
  rep.ok = ::pclose(p) == 0 && !rep.rss_after.empty();
  return rep;
}

// ---------------------------------------------------------------------------------------------
// 1. Victoria Park.

struct VictoriaResult {
  bool ok = false;
  std::size_t poses = 0, landmarks = 0, measurements = 0;
  int updates = 0, initializations = 0, max_n = 0;
  double load_wall_s = 0;
  std::map<std::string, double> loop_s, replay_s;
  double bound_s = 0, eigen_lower_s = 0, eigen_mirror_s = 0, null_replay_s = 0, clock_read_s = 0;
};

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

// ---------------------------------------------------------------------------------------------
// 2. Scaling.

struct ScalingPoint {
  int M = 0, n = 0;
  std::map<std::string, double> prop_s, upd_s;  // per call
  double bound_s = 0;                           // one rank-2 downdate at n
  bool full = false;
  double full_setup_s = 0;
};

/// Calls per batch so that a batch takes about `batch_s`, from a calibration of `probe` calls.
int batchCount(double per_call_s, double batch_s, int lo, int hi) {
  const double c = per_call_s > 0 ? batch_s / per_call_s : hi;
  return static_cast<int>(std::max<double>(lo, std::min<double>(hi, c)));
}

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

// ---------------------------------------------------------------------------------------------
// The table.

const char* met(bool ok) { return ok ? "yes" : "NO"; }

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

void printMemory(const MemoryReport& mem) {
  std::printf(
      "\n== 3. Peak memory of a full Victoria Park replay of all estimators (one fresh "
      "process, getrusage ru_maxrss)\n");
  if (!mem.ok) {
    std::printf("   the memory child failed\n");
    return;
  }
  std::printf("   at start %.2f MiB, after loading the graph %.2f MiB\n", mem.rss_exec,
              mem.rss_loaded);
  for (const auto& [name, v] : mem.rss_after)
    std::printf("   peak after %-9s %7.2f MiB   (replay() %s: %.4f s, %s)\n", name.c_str(), v,
                name.c_str(), mem.cpu.at(name), mem.status.at(name).c_str());
  std::printf("   peak of the whole replay: %.2f MiB (target <= 50 MB: %s)\n",
              mem.rss_after.back().second, met(mem.rss_after.back().second * 1.048576 <= 50.0));
}

/// --json: the figures of sections 1-3 as printed, seconds per call (docs/performance.md).
void writeJson(const std::string& path, const VictoriaResult& v, const MemoryReport& mem,
               const std::vector<ScalingPoint>& pts, const Options& opt) {
  nlohmann::json j;
  j["version"] = output::version();
  j["clock"] = "thread CPU time (CLOCK_THREAD_CPUTIME_ID)";
  if (opt.victoria) {
    nlohmann::json vic;
    vic["poses"] = v.poses;
    vic["rounds"] = opt.rounds;
    vic["loop_s"] = v.loop_s;
    vic["replay_s"] = v.replay_s;
    vic["rank2_bound_s"] = v.bound_s;
    j["victoria_park"] = vic;
  }
  if (opt.scaling) {
    std::vector<std::string> names = perf::constantSizeEstimators();
    names.push_back("full-ukf");
    nlohmann::json sc = nlohmann::json::array();
    for (const ScalingPoint& p : pts) {
      nlohmann::json e;
      e["landmarks"] = p.M;
      e["n"] = p.n;
      e["update_s"] = p.upd_s;
      e["propagation_s"] = p.prop_s;
      e["rank2_bound_s"] = p.bound_s;
      sc.push_back(e);
    }
    nlohmann::json exponents;
    for (const auto& name : names) {
      std::vector<double> x, yu, yp;
      for (const ScalingPoint& p : pts) {
        if (!p.upd_s.count(name)) continue;
        x.push_back(p.n);
        yu.push_back(p.upd_s.at(name));
        yp.push_back(p.prop_s.at(name));
      }
      if (x.size() >= 2)
        exponents[name] = {{"update", perf::logLogSlope(x, yu)},
                           {"propagation", perf::logLogSlope(x, yp)}};
    }
    j["scaling"] = {{"rounds", opt.scaling_rounds},
                    {"full_ukf_budget_s", opt.full_budget_s},
                    {"points", sc},
                    {"exponents", exponents}};
  }
  if (opt.memory && mem.ok) j["peak_memory_mib"] = mem.rss_after.back().second;
  io::AtomicFile f(path);
  f.stream() << j.dump(2) << "\n";
  f.commit();
}

}  // namespace

int main(int argc, char** argv) {
  return app::runMain("ocslam-perf", [&]() -> int {
    Options opt;
    opt.dataset = perf::victoriaParkPath();
    std::string landmarks = "50,100,200,400,800,1600";
    po::options_description desc(
        "ocslam-perf: dataset and scaling benchmarks of the SLAM estimators, side by side in one "
        "run\n\n"
        "Usage: ocslam-perf [options]\n\n"
        "Prints one table: (1) Victoria Park estimator-loop CPU time of every estimator beside "
        "the O(n^2)\nlower bound (the bare rank-2 covariance downdates at the real state sizes) "
        "and the UKF / Std-EKF\nratios; (2) time per propagation and per update at M landmarks, "
        "fitted exponents and the\nfull-state UKF over the Std-UKF; (3) the peak memory of a full "
        "Victoria Park replay of all\nestimators, in a fresh child process. Times are thread CPU "
        "time; ratios come from the same run.\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")("version", "print the version and exit")(
        "json", po::value(&opt.json), "also write the figures as JSON to this file")(
        "dataset", po::value(&opt.dataset),
        "Victoria Park graph (default $OCSLAM_DATASETS/victoria_park_isam/victoria_park.txt)")(
        "rounds", po::value(&opt.rounds)->default_value(opt.rounds),
        "interleaved rounds of the Victoria Park timings (medians are reported)")(
        "scaling-rounds", po::value(&opt.scaling_rounds)->default_value(opt.scaling_rounds),
        "interleaved rounds of the scaling timings")(
        "landmarks", po::value(&landmarks)->default_value(landmarks),
        "landmark counts M of the scaling study, comma separated")(
        "batch", po::value(&opt.batch_s)->default_value(opt.batch_s, "0.04"),
        "seconds of calls per scaling sample")(
        "full-ukf-budget", po::value(&opt.full_budget_s)->default_value(opt.full_budget_s),
        "seconds the full-state UKF may spend in the scaling study")(
        "vp-full-ukf-budget", po::value(&opt.vp_full_budget_s)->default_value(opt.vp_full_budget_s),
        "seconds the full-state UKF may spend on Victoria Park (stopped there if it has not "
        "finished)")("no-vp-full-ukf", "leave the full-state UKF out of the Victoria Park replay")(
        "skip-victoria", "leave out section 1")("skip-scaling", "leave out section 2")(
        "skip-memory", "leave out section 3 (and the Victoria Park full-state UKF)");
    po::options_description hidden;
    hidden.add_options()("memory-child", "internal: run section 3's child");
    po::options_description all;
    all.add(desc).add(hidden);
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return app::kExitOk;
    }
    if (vm.count("version")) {
      std::cout << "ocslam-perf " << output::version() << "\n";
      return app::kExitOk;
    }
    opt.landmarks = parseIntList(landmarks);
    opt.vp_full = !vm.count("no-vp-full-ukf");
    opt.victoria = !vm.count("skip-victoria");
    opt.scaling = !vm.count("skip-scaling");
    opt.memory = !vm.count("skip-memory");
    if (opt.rounds < 1 || opt.scaling_rounds < 1) throw app::UsageError("rounds must be >= 1");
    if (vm.count("memory-child")) return memoryChild(opt);

    MemoryReport mem;
    if (opt.memory) {
      std::fprintf(stderr, "peak memory: replaying Victoria Park in a child process ...\n");
      mem = runMemoryChild(opt);
    }
    VictoriaResult vic;
    if (opt.victoria) {
      std::fprintf(stderr, "Victoria Park: %d rounds ...\n", opt.rounds);
      vic = runVictoria(opt);
    }
    std::vector<ScalingPoint> sc;
    if (opt.scaling) sc = runScaling(opt);

    std::printf(
        "ocslam-perf: thread CPU time (CLOCK_THREAD_CPUTIME_ID); every ratio from this "
        "run\n");
    if (opt.victoria) printVictoria(vic, mem, opt);
    if (opt.scaling) printScaling(sc, opt);
    if (opt.memory) printMemory(mem);
    if (!opt.json.empty()) writeJson(opt.json, vic, mem, sc, opt);
    return app::kExitOk;
  });
}
