// The estimator table (registry/estimator_registry.h): its rows, what each row's capabilities
// promise of the estimator its factory builds, lookups by name, the --filters lists, and the
// registration of an estimator from outside the table.

#include "ocslam/registry/estimator_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/estimators/estimator.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

using registry::EstimatorDescriptor;

/// The built-in rows (captured before any test registers one).
const std::vector<std::string> kBuiltIn = registry::estimatorNames();

core::Recording shortCircle() {
  sim::CircleScenario sc;
  sc.loops = 1;
  return sim::simulate(sc, 5);
}

std::string thrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

bool throws(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception&) {
    return true;
  }
  return false;
}

TEST(EstimatorRegistry, NamesAreUniqueWellFormedAndInTableOrder) {
  const auto& rows = registry::estimatorDescriptors();
  ASSERT_GE(rows.size(), kBuiltIn.size());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string& n = rows[i].name;
    EXPECT_TRUE(seen.insert(n).second) << "duplicate " << n;
    EXPECT_FALSE(n.empty());
    EXPECT_NE(n, "all");
    for (char c : n)
      EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.') << n;
    EXPECT_TRUE(n[0] != '-' && n[0] != '.') << n;
    EXPECT_FALSE(rows[i].description.empty()) << n;
    EXPECT_EQ(rows[i].description.find('\n'), std::string::npos) << n << ": one line";
    ASSERT_LT(i, registry::estimatorNames().size());
    EXPECT_EQ(registry::estimatorNames()[i], n);
  }
  EXPECT_EQ(registry::estimatorNames().size(), rows.size());
}

// Each built-in row's factory builds the estimator of that name, and its capabilities are what
// that estimator does.
TEST(EstimatorRegistry, EveryRowBuildsItsEstimatorWithTheCapabilitiesItClaims) {
  const core::Recording circle = shortCircle();
  core::Recording zero_start = circle;
  zero_start.start_cov.setZero();
  sim::CircleScenario bearing = sim::table2Scenario();
  bearing.loops = 1;
  const core::Recording bearing_only = sim::simulate(bearing, 3);
  for (const std::string& name : kBuiltIn) {
    SCOPED_TRACE(name);
    const EstimatorDescriptor& d = registry::findEstimator(name);
    estimators::EstimatorOptions opt;
    opt.log_jacobians = true;
    auto est = d.make(opt);
    ASSERT_NE(est, nullptr);
    EXPECT_EQ(est->name(), d.name);
    EXPECT_EQ(est->needsTruth(), d.needs_truth);
    EXPECT_EQ(est->readsUpcomingLandmarkIds(), d.looks_ahead_at_next_ids);
    EXPECT_EQ(dynamic_cast<const estimators::LandmarkFilter*>(est.get()) != nullptr,
              d.constant_size);
    EXPECT_EQ(registry::makeEstimator(name, opt)->name(), name);
    EXPECT_EQ(registry::onlyWhenNamed(name), !d.in_all);

    replay::replay(circle, *est);
    EXPECT_EQ(!est->jacobianLog().empty(), d.logs_jacobians);

    core::Recording truthless = circle;
    truthless.truth.clear();
    EXPECT_EQ(throws([&] { d.make({})->reset(truthless); }), d.needs_truth);

    // A zero START covariance makes every sigma-point factorisation need jitter.
    auto fresh = d.make({});
    replay::replay(zero_start, *fresh);
    EXPECT_EQ(fresh->counters().cholesky_jitters > 0, d.uses_sigma_points);

    EXPECT_EQ(!throws([&] { d.make({})->reset(bearing_only); }), d.supports_bearing_only);
  }
}

TEST(EstimatorRegistry, UnknownNamesAreRefusedWithTheValidOnes) {
  std::string expected = "unknown estimator 'no-such' (expected one of: ";
  for (const std::string& n : registry::estimatorNames()) expected += n + ", ";
  expected += "all)";
  EXPECT_EQ(thrownMessage([] { registry::findEstimator("no-such"); }), expected);
  EXPECT_EQ(thrownMessage([] { registry::makeEstimator("no-such", {}); }), expected);
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("std-ekf,no-such", true); }), expected);
  EXPECT_THROW(registry::findEstimator("all"), std::invalid_argument);
  EXPECT_THROW(registry::findEstimator(""), std::invalid_argument);
  EXPECT_FALSE(registry::onlyWhenNamed("no-such"));
  // The message the apps printed before the table (for the built-in rows).
  EXPECT_EQ(thrownMessage([] { registry::makeEstimator("x", {}); })
                .rfind("unknown estimator 'x' (expected one of: ideal-ekf, std-ekf, fej-ekf, "
                       "oc-ekf, std-ukf, oc-ukf, full-ukf, isam-like, ",
                       0),
            0u);
}

TEST(EstimatorRegistry, AllIsTheInAllRowsTheRecordingSupports) {
  // Written out by hand from the docs, not from the rows' flags: `all` is every estimator the
  // input supports except isam-like (docs/cli.md, docs/estimators.md), in report order, and the
  // Ideal-EKF is the one that refuses a recording without TRUTH lines (docs/conventions.md).
  const std::vector<std::string> with_truth = {"ideal-ekf", "std-ekf", "fej-ekf", "oc-ekf",
                                               "std-ukf",   "oc-ukf",  "full-ukf"};
  const std::vector<std::string> without_truth = {"std-ekf", "fej-ekf", "oc-ekf",
                                                  "std-ukf", "oc-ukf",  "full-ukf"};
  EXPECT_EQ(registry::parseEstimatorList("all", true), with_truth);
  EXPECT_EQ(registry::parseEstimatorList("all", false), without_truth);
  // Named ones follow "all"; repeats are dropped.
  for (const bool has_truth : {true, false}) {
    std::vector<std::string> list = has_truth ? with_truth : without_truth;
    list.push_back("isam-like");
    EXPECT_EQ(registry::parseEstimatorList("all,isam-like,all", has_truth), list) << has_truth;
    EXPECT_EQ(registry::parseEstimatorList("isam-like,all", has_truth).front(), "isam-like");
  }
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("ideal-ekf", false); }),
            "ideal-ekf needs a recording with TRUTH lines");
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("all,ideal-ekf", false); }),
            "ideal-ekf needs a recording with TRUTH lines");
  for (const std::string& name : without_truth)
    EXPECT_EQ(registry::parseEstimatorList(name, false), std::vector<std::string>{name});
}

TEST(EstimatorRegistry, ListsSplitOnCommasAndSpacesButRefuseEmptyItems) {
  const std::vector<std::string> two = {"std-ekf", "oc-ekf"};
  EXPECT_EQ(registry::parseEstimatorList("std-ekf,oc-ekf", false), two);
  EXPECT_EQ(registry::parseEstimatorList("std-ekf, oc-ekf", false), two);
  EXPECT_EQ(registry::parseEstimatorList(" std-ekf oc-ekf ", false), two);
  EXPECT_EQ(registry::parseEstimatorList("std-ekf oc-ekf,std-ekf", false), two);
  for (const char* bad : {"std-ekf,,oc-ekf", "std-ekf, ,oc-ekf", "std-ekf,", ",std-ekf", ","})
    EXPECT_EQ(thrownMessage([&] { registry::parseEstimatorList(bad, false); }),
              std::string("empty item in the estimator list '") + bad + "'")
        << bad;
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("", false); }),
            "no estimator named in ''");
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("  ", false); }),
            "no estimator named in '  '");
}

/// An estimator from outside the table: dead reckoning of the robot, no map. It claims to need
/// truth, so the tests that run every truthless-capable estimator leave it alone when the whole
/// binary runs in one process (registration is process-wide).
class DeadReckoning final : public estimators::Estimator {
 public:
  explicit DeadReckoning(const estimators::EstimatorOptions& o) : Estimator(o) {}
  std::string name() const override { return "test-dead-reckoning"; }
  bool needsTruth() const override { return true; }
  void propagate(const ControlVec& o, const ControlCov&, double dt) override {
    state_.setRobot(motion_->propagate(state_.robot(), o, dt));
    ++step_;
    ++counters_.propagations;
  }
  estimators::ObservationOutcome observe(const core::Observation&) override {
    return estimators::ObservationOutcome::kSkipped;
  }
};

EstimatorDescriptor deadReckoningRow() {
  EstimatorDescriptor d;
  d.name = "test-dead-reckoning";
  d.description = "dead reckoning (a test of registerEstimator)";
  d.make = [](const estimators::EstimatorOptions& o) -> std::unique_ptr<estimators::Estimator> {
    return std::make_unique<DeadReckoning>(o);
  };
  d.needs_truth = true;
  d.in_all = false;
  return d;
}

void registerDeadReckoningOnce() {
  static const bool done = [] {
    registry::registerEstimator(deadReckoningRow());
    return true;
  }();
  (void)done;
}

TEST(EstimatorRegistry, ARegisteredEstimatorIsUsableByName) {
  registerDeadReckoningOnce();
  const EstimatorDescriptor& d = registry::findEstimator("test-dead-reckoning");
  EXPECT_EQ(d.description, "dead reckoning (a test of registerEstimator)");
  EXPECT_EQ(registry::estimatorNames().back(), "test-dead-reckoning");
  auto est = registry::makeEstimator("test-dead-reckoning", {});
  ASSERT_NE(est, nullptr);
  EXPECT_EQ(est->name(), "test-dead-reckoning");
  const core::Recording rec = shortCircle();
  const replay::ReplayResult r = replay::replay(rec, *est);
  EXPECT_EQ(r.trajectory.size(), rec.steps.size());
  EXPECT_EQ(r.counters.propagations, static_cast<std::int64_t>(rec.steps.size()) - 1);

  const std::vector<std::string> named = {"std-ekf", "test-dead-reckoning"};
  EXPECT_EQ(registry::parseEstimatorList("std-ekf,test-dead-reckoning", true), named);
  EXPECT_EQ(thrownMessage([] { registry::parseEstimatorList("test-dead-reckoning", false); }),
            "test-dead-reckoning needs a recording with TRUTH lines");
  // Not in_all: "all" is unchanged, and the name is among the valid ones of an error.
  const auto all = registry::parseEstimatorList("all", true);
  EXPECT_EQ(std::find(all.begin(), all.end(), "test-dead-reckoning"), all.end());
  EXPECT_TRUE(registry::onlyWhenNamed("test-dead-reckoning"));
  EXPECT_NE(thrownMessage([] { registry::makeEstimator("x", {}); }).find("test-dead-reckoning"),
            std::string::npos);
}

TEST(EstimatorRegistry, DuplicateAndMalformedRegistrationsAreRefused) {
  registerDeadReckoningOnce();
  const std::size_t rows = registry::estimatorDescriptors().size();
  EXPECT_EQ(thrownMessage([] { registry::registerEstimator(deadReckoningRow()); }),
            "estimator 'test-dead-reckoning' is already registered");
  EstimatorDescriptor d = deadReckoningRow();
  d.name = kBuiltIn.front();
  EXPECT_EQ(thrownMessage([&] { registry::registerEstimator(d); }),
            "estimator '" + kBuiltIn.front() + "' is already registered");
  for (const char* bad : {"", "Upper", "under_score", "sp ace", ".dotted", "-dashed", "sl/ash"}) {
    d.name = bad;
    EXPECT_EQ(thrownMessage([&] { registry::registerEstimator(d); }),
              std::string("estimator name '") + bad + "' is not [a-z0-9][a-z0-9.-]*")
        << bad;
  }
  d.name = "all";
  EXPECT_THROW(registry::registerEstimator(d), std::invalid_argument);
  d.name = "test-no-factory";
  d.make = nullptr;
  EXPECT_EQ(thrownMessage([&] { registry::registerEstimator(d); }),
            "estimator 'test-no-factory' has no factory");
  EXPECT_EQ(registry::estimatorDescriptors().size(), rows);
}

}  // namespace
}  // namespace ocslam
