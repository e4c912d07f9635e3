// The JSON of a Monte-Carlo accumulator's sufficient statistics (output/accumulator_json.h,
// docs/sharding.md): the text of a one-run accumulator written out by hand, a non-finite sum,
// and the reader's refusals naming the field.

#include "ocslam/output/accumulator_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ocslam {
namespace {

/// One run of two steps; the landmark is mapped at step 1 only.
eval::PerStepErrors twoSteps() {
  eval::PerStepErrors e;
  e.valid = {1, 1};
  e.position_sq = {0.5, 2.0};
  e.heading_sq = {0.25, 0.0};
  e.pose_nees = {3.0, 1.5};
  e.position_var = {1.0, 0.125};
  e.heading_var = {0.0625, 0.0};
  e.landmark_sq = {0.0, 4.0};
  e.landmark_nees = {0.0, 2.0};
  e.landmark_count = {0, 2};
  return e;
}

// Keys in nlohmann's order (sorted); each sum of one number is that number as its one partial,
// a sum of nothing (no landmark mapped at step 0) has none.
constexpr const char* kTwoStepsJson =
    R"({"landmark_runs":[0,1],"runs":1,"steps":2,"sums":{"heading_sq":[[0.25],[0.0]],)"
    R"("heading_var":[[0.0625],[0.0]],"landmark_nees":[[],[2.0]],"landmark_sq":[[],[4.0]],)"
    R"("pose_nees":[[3.0],[1.5]],"position_sq":[[0.5],[2.0]],"position_var":[[1.0],[0.125]]}})";

TEST(AccumulatorJson, OneRunIsItsNumbersAsPartials) {
  eval::MonteCarloAccumulator a;
  a.add(twoSteps());
  EXPECT_EQ(output::accumulatorJson(a).dump(), kTwoStepsJson);
}

TEST(AccumulatorJson, ReadsTheHandWrittenTextBack) {
  const eval::MonteCarloAccumulator a =
      output::accumulatorFromJson(nlohmann::json::parse(kTwoStepsJson));
  EXPECT_EQ(a.runs(), 1);
  EXPECT_EQ(a.positionRmse(), (std::vector<double>{std::sqrt(0.5), std::sqrt(2.0)}));
  EXPECT_EQ(a.headingRmse(), (std::vector<double>{0.5, 0.0}));
  EXPECT_EQ(a.poseNees(), (std::vector<double>{3.0, 1.5}));
  EXPECT_EQ(a.landmarkRmse(), (std::vector<double>{0.0, 2.0}));  // step 0: no landmark mapped
  EXPECT_EQ(a.landmarkNees(), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(a.positionSigma(), (std::vector<double>{1.0, std::sqrt(0.125)}));
  EXPECT_EQ(a.headingSigma(), (std::vector<double>{0.25, 0.0}));
  EXPECT_EQ(output::accumulatorJson(a).dump(), kTwoStepsJson);
}

TEST(AccumulatorJson, ANonFiniteSumIsWrittenAsItsSpecialPart) {
  eval::PerStepErrors e = twoSteps();
  e.pose_nees[0] = std::numeric_limits<double>::infinity();
  eval::MonteCarloAccumulator a;
  a.add(e);
  const nlohmann::json j = output::accumulatorJson(a);
  EXPECT_EQ(j["sums"]["pose_nees"][0].dump(), R"({"partials":[],"special":"inf"})");
  // A study's sums are finite: the reader refuses this one, naming it.
  try {
    output::accumulatorFromJson(j);
    FAIL() << "an infinite NEES sum was accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_EQ(std::string(ex.what()),
              "sums.pose_nees[0]: expected a finite, non-negative sum (of squares or NEES "
              "values)");
  }
}

TEST(AccumulatorJson, RefusalsNameTheField) {
  const auto message = [](const std::string& text) {
    try {
      output::accumulatorFromJson(nlohmann::json::parse(text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(R"({"runs":-1,"steps":2})"), "accumulator: expected \"runs\" (a count)");
  EXPECT_EQ(message(R"({"runs":1,"steps":2.5})"), "accumulator: expected \"steps\" (a count)");
  EXPECT_EQ(message(R"({"runs":0,"steps":7})"), "accepted");  // no runs: nothing else is read
  std::string short_series = kTwoStepsJson;
  short_series.replace(short_series.find("[[0.25],[0.0]]"), 14, "[[0.25]]");
  EXPECT_EQ(message(short_series), "sums.heading_sq: expected an array of 2 sums");
  std::string too_many = kTwoStepsJson;
  too_many.replace(too_many.find("[0,1]"), 5, "[0,2]");
  EXPECT_EQ(message(too_many), "landmark_runs: expected counts between 0 and runs");
}

}  // namespace
}  // namespace ocslam
