// ocslam-bench: Google Benchmark micro figures of the estimators.
//   BM_Propagate/<estimator>/M   one propagation of a state with M landmarks (n = 3 + 2M)
//   BM_Update/<estimator>/M      one update of a landmark already in that state
//   BM_Rank2Downdate/n           the bare symmetric rank-2 downdate P -= W W^T (the lower bound)
//   BM_EigenRankUpdateMirror/n   the same with Eigen's lower rankUpdate and a column mirror
//   BM_ThreadCpuClock            one CLOCK_THREAD_CPUTIME_ID read (replay() makes two a step)
//   BM_VictoriaParkLoop/<est>    the whole Victoria Park estimator loop (if the dataset is there)
// The state-size sweeps use the landmark counts of ocslam-perf's scaling study.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "perf_common.h"

namespace {

using namespace ocslam;

const core::Recording& scalingRecording(int M) {
  static std::map<int, std::unique_ptr<core::Recording>> cache;
  auto& r = cache[M];
  if (!r) r = std::make_unique<core::Recording>(perf::scalingRecording(M));
  return *r;
}

void BM_Propagate(benchmark::State& state, const std::string& name) {
  const core::Recording& rec = scalingRecording(static_cast<int>(state.range(0)));
  auto est = perf::preparedEstimator(name, rec);
  std::vector<int> ids;
  for (const auto& obs : rec.steps[0].observations) ids.push_back(obs.landmark_id);
  std::size_t k = 0;
  const std::size_t steps = rec.steps.size() - 1;
  for (auto _ : state) {
    const core::Step& prev = rec.steps[k % steps];
    est->setUpcomingLandmarkIds(ids);
    est->propagate(prev.control, prev.Q, rec.steps[k % steps + 1].t - prev.t);
    ++k;
  }
  state.counters["n"] = est->state().dim();
}

void BM_Update(benchmark::State& state, const std::string& name) {
  const core::Recording& rec = scalingRecording(static_cast<int>(state.range(0)));
  auto est = perf::preparedEstimator(name, rec);
  const auto& obs = rec.steps[0].observations;
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(est->observe(obs[k++ % obs.size()]));
  state.counters["n"] = est->state().dim();
}

void BM_Rank2Downdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  perf::DowndateBound bound(n);
  for (auto _ : state) bound.once(n);
  state.SetBytesProcessed(state.iterations() * 2 * sizeof(double) * n * n);
}

void BM_EigenRankUpdateMirror(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  perf::DowndateBound bound(n);
  const std::vector<int> one(1, n);
  for (auto _ : state) benchmark::DoNotOptimize(bound.runEigenWithMirror(one));
}

void BM_ThreadCpuClock(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(core::threadCpuSeconds());
}

void BM_VictoriaParkLoop(benchmark::State& state, const std::string& name) {
  static const core::Recording rec = io::loadVictoriaParkGraph(perf::victoriaParkPath(), {});
  auto est = registry::makeEstimator(name, {});
  for (auto _ : state) benchmark::DoNotOptimize(perf::runLoop(rec, *est).cpu_s);
}

void registerAll() {
  const std::vector<int> Ms = {50, 100, 200, 400, 800, 1600};
  for (const std::string& name : perf::constantSizeEstimators()) {
    auto* p = benchmark::RegisterBenchmark(("BM_Propagate/" + name).c_str(), BM_Propagate, name);
    auto* u = benchmark::RegisterBenchmark(("BM_Update/" + name).c_str(), BM_Update, name);
    for (int M : Ms) {
      p->Arg(M);
      u->Arg(M);
    }
  }
  // The cubic baseline: only the sizes whose set-up (M cubic initialisations) takes seconds.
  for (int M : {50, 100}) {
    benchmark::RegisterBenchmark("BM_Propagate/full-ukf", BM_Propagate, std::string("full-ukf"))
        ->Arg(M)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_Update/full-ukf", BM_Update, std::string("full-ukf"))
        ->Arg(M)
        ->Unit(benchmark::kMillisecond);
  }
  auto* r2 = benchmark::RegisterBenchmark("BM_Rank2Downdate", BM_Rank2Downdate);
  auto* em = benchmark::RegisterBenchmark("BM_EigenRankUpdateMirror", BM_EigenRankUpdateMirror);
  for (int M : Ms) {
    r2->Arg(3 + 2 * M);
    em->Arg(3 + 2 * M);
  }
  r2->Arg(305);
  em->Arg(305);
  benchmark::RegisterBenchmark("BM_ThreadCpuClock", BM_ThreadCpuClock);
  if (std::filesystem::exists(perf::victoriaParkPath()))
    for (const std::string& name : perf::constantSizeEstimators())
      benchmark::RegisterBenchmark(("BM_VictoriaParkLoop/" + name).c_str(), BM_VictoriaParkLoop,
                                   name)
          ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
