#include "perf_memory.h"

#include <unistd.h>

#include <climits>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "perf_common.h"

namespace ocslam::perf {
namespace {

std::string self() {
  char buf[PATH_MAX];
  const ssize_t len = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (len <= 0) throw std::runtime_error("cannot find /proc/self/exe");
  buf[len] = 0;
  return buf;
}

}  // namespace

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

}  // namespace ocslam::perf
