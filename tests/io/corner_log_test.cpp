// Corner-log loader and writer (docs/formats.md, "Corner log (corner-log 1)").

#include "ocslam/io/corner_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/line_reader.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"

namespace ocslam {
namespace {

using testing::TempDir;
using testing::writeFile;

// The example of docs/formats.md, "Corner log (corner-log 1)", verbatim.
const char* kFormatDocExample =
    "# 4 seconds of a robot driving straight, seeing one corner twice\n"
    "FORMAT corner-log 1\n"
    "START 0.0 0 0 0 0.001 0.001 0.0001\n"
    "ODOM 0.0 0.25 0.0 0.0035 0.0141\n"
    "CORNER 0.0 7 4.12 0.245 0.412 0.1745\n"
    "ODOM 1.0 0.25 0.0 0.0035 0.0141\n"
    "ODOM 2.0 0.25 0.0 0.0035 0.0141\n"
    "CORNER 2.0 7 3.70 0.277 0.370 0.1745\n"
    "ODOM 3.0 0.25 0.0 0.0035 0.0141\n"
    "KNOWN 7 4.0 1.0 0.01\n";

core::Recording loadText(const TempDir& dir, const std::string& text,
                         const std::string& name = "log.clog") {
  const std::string path = dir / name;
  writeFile(path, text);
  return io::loadCornerLog(path);
}

void expectIsFormatDocExample(const core::Recording& rec) {
  ASSERT_EQ(rec.steps.size(), 4u);
  EXPECT_EQ(rec.motion->name(), "unicycle");
  EXPECT_EQ(rec.measurement->name(), "range-bearing");
  EXPECT_EQ(rec.measurementCount(), 2u);
  EXPECT_EQ(rec.landmarkCount(), 1u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(rec.steps[k].t, static_cast<double>(k));
    EXPECT_EQ(rec.steps[k].control(0), 0.25);
    EXPECT_EQ(rec.steps[k].control(1), 0.0);
    EXPECT_EQ(rec.steps[k].Q(0, 0), 0.0035 * 0.0035);
    EXPECT_EQ(rec.steps[k].Q(1, 1), 0.0141 * 0.0141);
    EXPECT_EQ(rec.steps[k].Q(0, 1), 0.0);
  }
  EXPECT_EQ(rec.steps[0].observations.size(), 1u);
  EXPECT_EQ(rec.steps[1].observations.size(), 0u);
  EXPECT_EQ(rec.steps[2].observations.size(), 1u);
  EXPECT_EQ(rec.steps[3].observations.size(), 0u);
  const core::Observation& first = rec.steps[0].observations[0];
  EXPECT_EQ(first.landmark_id, 7);
  EXPECT_EQ(first.z(0), 4.12);
  EXPECT_EQ(first.z(1), 0.245);
  EXPECT_EQ(first.R(0, 0), 0.412 * 0.412);
  EXPECT_EQ(first.R(1, 1), 0.1745 * 0.1745);
  EXPECT_EQ(first.line, 5);
  EXPECT_EQ(rec.steps[2].observations[0].line, 8);
  EXPECT_EQ(rec.steps[2].observations[0].z(0), 3.70);
  EXPECT_EQ(rec.start, core::Pose2::Zero());
  EXPECT_EQ(rec.start_cov(0, 0), 0.001 * 0.001);
  EXPECT_EQ(rec.start_cov(2, 2), 0.0001 * 0.0001);
  EXPECT_EQ(rec.start_cov(0, 1), 0.0);
  ASSERT_EQ(rec.known.count(7), 1u);
  EXPECT_EQ(rec.known.at(7).p, Eigen::Vector2d(4.0, 1.0));
  EXPECT_EQ(rec.known.at(7).sigma, 0.01);
  EXPECT_FALSE(rec.hasTruth());
  EXPECT_TRUE(rec.truth_landmarks.empty());
}

TEST(CornerLog, FormatDocExampleLoads) {
  TempDir dir;
  const core::Recording rec = loadText(dir, kFormatDocExample);
  expectIsFormatDocExample(rec);
  EXPECT_EQ(rec.source, dir / "log.clog");
}

TEST(CornerLog, LegitimateVariantsLoad) {
  TempDir dir;
  const std::string base = kFormatDocExample;
  std::string crlf;
  for (char c : base) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  expectIsFormatDocExample(loadText(dir, crlf, "crlf.clog"));

  std::string no_final_newline = base;
  no_final_newline.pop_back();
  expectIsFormatDocExample(loadText(dir, no_final_newline, "nonl.clog"));

  std::string trailing_spaces;
  for (char c : base) trailing_spaces += (c == '\n') ? std::string("  \t \n") : std::string(1, c);
  expectIsFormatDocExample(loadText(dir, trailing_spaces, "spaces.clog"));

  // Comments (whole-line, trailing, before FORMAT), blank lines, tabs between fields.
  const std::string commented =
      "\n# leading comment\n   \n"
      "FORMAT corner-log 1   # the version line\n"
      "\n"
      "START\t0.0 0 0 0 0.001 0.001 0.0001\n"
      "ODOM 0.0 0.25 0.0 0.0035 0.0141 # first pose\n"
      "CORNER 0.0 7 4.12 0.245 0.412 0.1745\n"
      "ODOM 1.0   0.25 0.0 0.0035 0.0141\n"
      "# a comment between records\n"
      "ODOM 2.0 0.25 0.0 0.0035 0.0141\n"
      "CORNER 2.0 7 3.70 0.277 0.370 0.1745\n"
      "ODOM 3.0 0.25 0.0 0.0035 0.0141\n"
      "\n\n"
      "KNOWN 7 4.0 1.0 0.01\n"
      "# trailing comment";
  const core::Recording rec = loadText(dir, commented, "comments.clog");
  ASSERT_EQ(rec.steps.size(), 4u);
  EXPECT_EQ(rec.measurementCount(), 2u);
  EXPECT_EQ(rec.steps[0].observations[0].line, 8);
  EXPECT_EQ(rec.steps[2].observations[0].z(1), 0.277);
  EXPECT_EQ(rec.known.size(), 1u);
}

TEST(CornerLog, BearingsAndHeadingsAreWrappedAndTruthIsAligned) {
  TempDir dir;
  const core::Recording rec = loadText(dir,
                                       "FORMAT corner-log 1\n"
                                       "START 5 1 2 7 0.1 0.2 0.3\n"
                                       "ODOM 5 0.5 0.1 0.01 0.02\n"
                                       "TRUTH 5 1.5 2.5 -4\n"
                                       "CORNER 5 3 2.0 4.0 0.1 0.01\n"
                                       "ODOM 6 0.5 0.1 0.01 0.02\n"
                                       "CORNER 6 0 1.0 -0.5 0.1 0.01\n"
                                       "TRUTH 6 1.6 2.6 0.2\n"
                                       "TRUTH_CORNER 3 4 5\n"
                                       "TRUTH_CORNER 0 -1 -2\n");
  ASSERT_EQ(rec.steps.size(), 2u);
  EXPECT_NEAR(rec.start(2), 7 - 2 * core::kPi, 1e-15);
  EXPECT_EQ(rec.start(0), 1.0);
  EXPECT_EQ(rec.start_cov(1, 1), 0.2 * 0.2);
  EXPECT_NEAR(rec.steps[0].observations[0].z(1), 4.0 - 2 * core::kPi, 1e-15);
  ASSERT_TRUE(rec.hasTruth());
  EXPECT_NEAR(rec.truth[0](2), -4 + 2 * core::kPi, 1e-15);
  EXPECT_EQ(rec.truth[1], core::Pose2(1.6, 2.6, 0.2));
  ASSERT_EQ(rec.truth_landmarks.size(), 2u);
  EXPECT_EQ(rec.truth_landmarks.at(0), Eigen::Vector2d(-1, -2));
  EXPECT_EQ(rec.truth_landmarks.at(3), Eigen::Vector2d(4, 5));
}

void expectSameNumbers(const core::Recording& a, const core::Recording& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.start_cov, b.start_cov);
  EXPECT_EQ(a.motion->name(), b.motion->name());
  EXPECT_EQ(a.measurement->name(), b.measurement->name());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const core::Step &sa = a.steps[k], &sb = b.steps[k];
    ASSERT_EQ(sa.t, sb.t) << "step " << k;
    ASSERT_EQ(sa.control, sb.control) << "step " << k;
    ASSERT_EQ(sa.Q, sb.Q) << "step " << k;
    ASSERT_EQ(sa.observations.size(), sb.observations.size()) << "step " << k;
    for (std::size_t i = 0; i < sa.observations.size(); ++i) {
      ASSERT_EQ(sa.observations[i].landmark_id, sb.observations[i].landmark_id);
      ASSERT_EQ(sa.observations[i].z, sb.observations[i].z) << "step " << k << " obs " << i;
      ASSERT_EQ(sa.observations[i].R, sb.observations[i].R) << "step " << k << " obs " << i;
    }
  }
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t k = 0; k < a.truth.size(); ++k) ASSERT_EQ(a.truth[k], b.truth[k]) << k;
  ASSERT_EQ(a.truth_landmarks.size(), b.truth_landmarks.size());
  for (const auto& [id, p] : a.truth_landmarks) EXPECT_EQ(b.truth_landmarks.at(id), p);
  ASSERT_EQ(a.known.size(), b.known.size());
  for (const auto& [id, k] : a.known) {
    EXPECT_EQ(b.known.at(id).p, k.p);
    EXPECT_EQ(b.known.at(id).sigma, k.sigma);
  }
}

TEST(CornerLog, WriteThenLoadIsBitIdentical) {
  sim::CircleScenario scenario;
  scenario.loops = 1;
  const core::Recording written = sim::simulate(scenario, 42);
  ASSERT_GT(written.measurementCount(), 100u);
  TempDir dir;
  const std::string path = dir / "round.clog";
  io::writeCornerLog(written, path);
  const core::Recording loaded = io::loadCornerLog(path);
  expectSameNumbers(written, loaded);
  // Writing what was loaded gives the same bytes (apart from the source comment).
  core::Recording reloaded_source = loaded;
  reloaded_source.source = written.source;
  EXPECT_EQ(io::cornerLogText(reloaded_source), testing::readFile(path));
}

TEST(CornerLog, AwkwardNumbersRoundTrip) {
  core::Recording rec;
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start = core::Pose2(1.0 / 3.0, -1e-300, core::kPi);
  // Covariances are written as standard deviations: a variance reloads bit-identically when it
  // is the square of a double (as every loaded or simulated one is), so build them that way.
  const auto sq = [](double s) { return s * s; };
  rec.start_cov = Eigen::Vector3d(sq(1e-10), sq(0.1), sq(2.0 / 7.0)).asDiagonal();
  // Awkward, but inside the loader's value ranges (docs/reliability.md): the bounds themselves,
  // values just inside them, tiny and non-terminating ones.
  const std::vector<double> times = {-1e9 / 3.0, 0.1 + 0.2, io::kMaxTime};
  for (double t : times) {
    core::Step step;
    step.t = t;
    step.control.resize(2);
    step.control << std::nextafter(0.25, 1.0), -1e-300;
    step.Q = Eigen::Vector2d(sq(std::sqrt(2.0)), sq(1e-150)).asDiagonal();
    core::Observation obs;
    obs.landmark_id = 2147483647;
    obs.z.resize(2);
    obs.z << std::nextafter(io::kMinRange, 1.0), -core::kPi + 1e-15;
    obs.R = Eigen::Vector2d(sq(3.0), sq(std::exp(1.0))).asDiagonal();
    step.observations.push_back(obs);
    rec.steps.push_back(step);
    rec.truth.push_back(core::Pose2(t / 1e4, 1.0 / 7.0, -2.0));
  }
  rec.known[0] = {Eigen::Vector2d(-io::kMaxCoordinate, -1e-7), 1.0 / 9.0};
  rec.truth_landmarks[0] = Eigen::Vector2d(0.1, 0.7);
  TempDir dir;
  io::writeCornerLog(rec, dir / "awkward.clog");
  expectSameNumbers(rec, io::loadCornerLog(dir / "awkward.clog"));
}

TEST(CornerLog, TheWriterRefusesWhatTheLoaderWouldReject) {
  const auto base = [] {
    core::Recording rec;
    rec.motion = std::make_shared<models::UnicycleModel>();
    rec.measurement = std::make_shared<models::RangeBearingModel>();
    rec.start_cov = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
    core::Step step;
    step.control = ControlVec::Zero(2);
    step.Q = Eigen::Vector2d(0.01, 0.01).asDiagonal();
    core::Observation obs;
    obs.landmark_id = 1;
    obs.z = MeasVec::Constant(2, 1.0);
    obs.R = Eigen::Vector2d(0.01, 0.01).asDiagonal();
    step.observations.push_back(obs);
    rec.steps.push_back(step);
    return rec;
  };
  EXPECT_NO_THROW(io::cornerLogText(base()));
  core::Recording r = base();
  r.steps[0].t = 2 * io::kMaxTime;
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
  r = base();
  r.steps[0].control(0) = 1e155;
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
  r = base();
  r.steps[0].observations[0].z(0) = 1e-300;
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
  r = base();
  r.known[3] = {Eigen::Vector2d(1e300, 0.0), 0.1};
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
  r = base();
  r.truth_landmarks[3] = Eigen::Vector2d(0.0, -2e6);
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
  r = base();
  r.truth.push_back(core::Pose2(1e300, 0.0, 0.0));
  EXPECT_THROW(io::cornerLogText(r), std::invalid_argument);
}

TEST(CornerLog, WriterRejectsWhatTheFormatCannotHold) {
  sim::CircleScenario scenario;
  scenario.loops = 1;
  core::Recording rec = sim::simulate(scenario, 1);
  TempDir dir;
  core::Recording bad = rec;
  bad.steps[3].Q(0, 1) = bad.steps[3].Q(1, 0) = 1e-6;
  EXPECT_THROW(io::writeCornerLog(bad, dir / "a.clog"), std::invalid_argument);
  std::size_t seen = 0;
  while (rec.steps.at(seen).observations.empty()) ++seen;
  bad = rec;
  bad.steps[seen].observations[0].landmark_id = -1;
  EXPECT_THROW(io::writeCornerLog(bad, dir / "b.clog"), std::invalid_argument);
  bad = rec;
  bad.measurement = std::make_shared<models::BearingOnlyModel>();
  EXPECT_THROW(io::writeCornerLog(bad, dir / "c.clog"), std::invalid_argument);
  bad = rec;
  bad.steps[5].control(0) = std::nan("");
  EXPECT_THROW(io::writeCornerLog(bad, dir / "d.clog"), std::invalid_argument);
  bad = rec;
  bad.steps[5].control(1) = 5e-324;  // subnormal: the loader's strtod reports underflow
  EXPECT_THROW(io::writeCornerLog(bad, dir / "e.clog"), std::invalid_argument);
  bad = rec;
  bad.steps[7].t = bad.steps[6].t;
  EXPECT_THROW(io::writeCornerLog(bad, dir / "f.clog"), std::invalid_argument);
  EXPECT_NO_THROW(io::writeCornerLog(rec, dir / "good.clog"));
  EXPECT_TRUE(std::filesystem::exists(dir / "good.clog"));
  // Nothing was left behind under the final names.
  for (const char* name : {"a.clog", "b.clog", "c.clog", "d.clog", "e.clog", "f.clog"})
    EXPECT_FALSE(std::filesystem::exists(dir / name)) << name;
}

TEST(CornerLog, MissingFileIsInputError) {
  TempDir dir;
  EXPECT_THROW(io::loadCornerLog(dir / "does-not-exist.clog"), core::InputError);
}

// ---- every error case: "file:LINE: what was expected" ---------------------------------------

struct BadLog {
  const char* name;      // what the case is about
  std::string text;      // the whole file
  int line;              // the line the error must name
  const char* expected;  // a word or phrase of the message about what was expected
};

const std::string kHead = "FORMAT corner-log 1\nSTART 0 0 0 0 0.001 0.001 0.0001\n";  // lines 1-2
const std::string kOdom0 = "ODOM 0 0.25 0.025 0.0035 0.0141\n";
const std::string kOdom1 = "ODOM 1 0.25 0.025 0.0035 0.0141\n";

std::vector<BadLog> badLogs() {
  return {
      {"unknown record", kHead + kOdom0 + "LASER 0 1 2 3\n", 4, "unknown record 'LASER'"},
      {"lower-case record", kHead + "odom 0 0.25 0.025 0.0035 0.0141\n", 3, "unknown record"},
      {"ODOM with too few fields", kHead + "ODOM 0 0.25 0.025 0.0035\n", 3, "expects 6 fields"},
      {"ODOM with too many fields", kHead + "ODOM 0 0.25 0.025 0.0035 0.01 7\n", 3,
       "expects 6 fields"},
      {"CORNER field count", kHead + kOdom0 + "CORNER 0 1 2.0 0.1 0.1\n", 4, "expects 7 fields"},
      {"START field count", "FORMAT corner-log 1\nSTART 0 0 0 0 0.001 0.001\n", 2,
       "expects 8 fields"},
      {"KNOWN field count", kHead + "KNOWN 1 2 3\n", 3, "expects 5 fields"},
      {"TRUTH field count", kHead + kOdom0 + "TRUTH 0 1 2\n", 4, "expects 5 fields"},
      {"TRUTH_CORNER field count", kHead + "TRUTH_CORNER 1 2\n", 3, "expects 4 fields"},
      {"non-numeric v", kHead + "ODOM 0 fast 0.025 0.0035 0.0141\n", 3, "finite number"},
      {"number with a unit", kHead + kOdom0 + "CORNER 0 1 2.0m 0.1 0.1 0.1\n", 4, "finite number"},
      {"nan bearing", kHead + kOdom0 + "CORNER 0 1 2.0 nan 0.1 0.1\n", 4, "finite number"},
      {"inf x", kHead + "KNOWN 1 inf 0 0.01\n", 3, "finite number"},
      {"overflowing time", kHead + "ODOM 1e999 0.25 0.025 0.0035 0.0141\n", 3, "finite number"},
      {"zero sv", kHead + "ODOM 0 0.25 0.025 0 0.0141\n", 3, "sv must be positive"},
      {"negative sw", kHead + "ODOM 0 0.25 0.025 0.0035 -0.0141\n", 3, "sw must be positive"},
      {"zero sr", kHead + kOdom0 + "CORNER 0 1 2.0 0.1 0 0.1\n", 4, "sr must be positive"},
      {"negative sb", kHead + kOdom0 + "CORNER 0 1 2.0 0.1 0.1 -1\n", 4, "sb must be positive"},
      {"zero START sphi", "FORMAT corner-log 1\nSTART 0 0 0 0 0.001 0.001 0\n", 2,
       "sphi must be positive"},
      {"zero KNOWN s", kHead + "KNOWN 1 2 3 0\n", 3, "s must be positive"},
      {"decreasing ODOM time", kHead + kOdom0 + kOdom1 + "ODOM 0.5 0.25 0.025 0.0035 0.0141\n", 5,
       "decreases"},
      {"repeated ODOM time", kHead + kOdom0 + kOdom1 + kOdom1, 5, "strictly increasing"},
      {"TRUTH time before ODOM time", kHead + kOdom0 + kOdom1 + "TRUTH 0.5 0 0 0\n", 5,
       "decreases"},
      {"CORNER before any ODOM", kHead + "CORNER 0 1 2.0 0.1 0.1 0.1\n" + kOdom0, 3,
       "before the first ODOM"},
      {"CORNER time after its ODOM", kHead + kOdom0 + "CORNER 0.5 1 2.0 0.1 0.1 0.1\n" + kOdom1, 4,
       "most recent ODOM time"},
      {"CORNER time in the past", kHead + kOdom0 + kOdom1 + "CORNER 0 1 2.0 0.1 0.1 0.1\n", 5,
       "decreases"},
      {"duplicate START", kHead + "START 0 0 0 0 0.001 0.001 0.0001\n" + kOdom0, 3,
       "duplicate START"},
      {"START after ODOM", kHead + kOdom0 + "START 0 0 0 0 0.001 0.001 0.0001\n", 4,
       "duplicate START"},
      {"missing START", "FORMAT corner-log 1\n" + kOdom0, 2, "ODOM before START"},
      {"START time not the first ODOM time",
       "FORMAT corner-log 1\nSTART 0 0 0 0 0.001 0.001 0.0001\n" + kOdom1, 3,
       "differs from the START time"},
      {"missing FORMAT", "START 0 0 0 0 0.001 0.001 0.0001\n" + kOdom0, 1,
       "expected 'FORMAT corner-log 1'"},
      {"missing FORMAT after comments", "# a log\n\n" + kOdom0, 3,
       "expected 'FORMAT corner-log 1'"},
      {"wrong format version", "FORMAT corner-log 2\nSTART 0 0 0 0 0.001 0.001 0.0001\n" + kOdom0,
       1, "expected exactly 'FORMAT corner-log 1'"},
      {"format line with extra fields", "FORMAT corner-log 1 x\n", 1,
       "expected exactly 'FORMAT corner-log 1'"},
      {"wrong format name", "FORMAT corner_log 1\n", 1, "expected exactly 'FORMAT corner-log 1'"},
      {"second FORMAT", kHead + "FORMAT corner-log 1\n" + kOdom0, 3, "second FORMAT"},
      {"negative CORNER id", kHead + kOdom0 + "CORNER 0 -1 2.0 0.1 0.1 0.1\n", 4,
       "id must be in [0,"},
      {"non-integer CORNER id", kHead + kOdom0 + "CORNER 0 1.5 2.0 0.1 0.1 0.1\n", 4,
       "(id) must be an integer"},
      {"id beyond int", kHead + kOdom0 + "CORNER 0 4294967296 2.0 0.1 0.1 0.1\n", 4,
       "id must be in [0,"},
      {"negative KNOWN id", kHead + "KNOWN -3 1 2 0.01\n", 3, "id must be in [0,"},
      {"non-integer TRUTH_CORNER id", kHead + "TRUTH_CORNER 1e2 1 2\n", 3, "must be an integer"},
      {"duplicate KNOWN id", kHead + "KNOWN 4 1 2 0.01\nKNOWN 5 1 2 0.01\nKNOWN 4 1 3 0.01\n", 5,
       "duplicate KNOWN id 4"},
      {"duplicate TRUTH_CORNER id", kHead + kOdom0 + "TRUTH_CORNER 9 1 2\nTRUTH_CORNER 9 1 2\n", 5,
       "duplicate TRUTH_CORNER id 9"},
      {"negative range", kHead + kOdom0 + "CORNER 0 1 -2.0 0.1 0.1 0.1\n", 4,
       "range must be positive"},
      {"zero range", kHead + kOdom0 + "CORNER 0 1 0 0.1 0.1 0.1\n", 4, "range must be positive"},
      {"empty file", "", 1, "expected 'FORMAT corner-log 1'"},
      {"only comments", "# nothing\n\n# here\n", 4, "expected 'FORMAT corner-log 1'"},
      {"no ODOM", kHead + "KNOWN 1 2 3 0.01\n", 4, "without any ODOM"},
      {"no ODOM and no START", "FORMAT corner-log 1\n", 2, "without any ODOM"},
      {"TRUTH missing for a later ODOM", kHead + kOdom0 + "TRUTH 0 0 0 0\n" + kOdom1, 5,
       "one TRUTH after every ODOM"},
      {"TRUTH missing for the first ODOM", kHead + kOdom0 + kOdom1 + "TRUTH 1 0 0 0\n", 3,
       "one TRUTH after every ODOM"},
      {"two TRUTH lines for one ODOM", kHead + kOdom0 + "TRUTH 0 0 0 0\nTRUTH 0 0 0 0\n", 5,
       "second TRUTH"},
      {"TRUTH before any ODOM", kHead + "TRUTH 0 0 0 0\n" + kOdom0, 3,
       "TRUTH before the first ODOM"},
      {"TRUTH of a later time", kHead + kOdom0 + "TRUTH 1 0 0 0\n" + kOdom1, 4,
       "most recent ODOM time"},
      {"binary garbage", kHead + "ODOM 0 0.25 \x01 0.0035 0.0141\n", 3, "printable ASCII"},
  };
}

TEST(CornerLogErrors, EveryBadLogNamesFileLineAndWhatWasExpected) {
  TempDir dir;
  int checked = 0;
  for (const BadLog& bad : badLogs()) {
    SCOPED_TRACE(bad.name);
    const std::string path = dir / "bad.clog";
    writeFile(path, bad.text);
    try {
      io::loadCornerLog(path);
      ADD_FAILURE() << "loaded without error";
    } catch (const core::InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.line(), bad.line) << message;
      EXPECT_EQ(message.rfind(path + ":" + std::to_string(bad.line) + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(bad.expected), std::string::npos)
          << message << "\n  should mention: " << bad.expected;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(badLogs().size()));
}

TEST(CornerLogErrors, CrlfFilesReportTheSameLines) {
  TempDir dir;
  const std::string text = kHead + kOdom0 + "\r\nCORNER 0 1 -2.0 0.1 0.1 0.1\r\n";
  std::string crlf;
  for (char c : text)
    crlf += (c == '\n' && (crlf.empty() || crlf.back() != '\r')) ? std::string("\r\n")
                                                                 : std::string(1, c);
  writeFile(dir / "crlf.clog", crlf);
  try {
    io::loadCornerLog(dir / "crlf.clog");
    FAIL() << "loaded without error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();
  }
}

}  // namespace
}  // namespace ocslam
