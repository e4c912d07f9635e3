#include "perf_json.h"

#include <nlohmann/json.hpp>

#include "ocslam/io/atomic_file.h"
#include "ocslam/output/version.h"
#include "perf_common.h"

namespace ocslam::perf {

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

}  // namespace ocslam::perf
