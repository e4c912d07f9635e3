// The iSAM 1.6 estimator (isam-1.6) on an excerpt of the Victoria Park graph against the dense
// reference of isam16_fixtures.h (docs/estimators.md, "iSAM 1.6 (isam-1.6)"). This file holds
// the dataset-tier cases (tests/README.md); the topic's unit cases are in isam16_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "isam16_fixtures.h"
#include "ocslam/batch/isam16.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/replay/replay_engine.h"
#include "test_support.h"

namespace ocslam {
namespace {

TEST(Isam16VictoriaPark, ExcerptEqualsTheDenseReferenceAtEveryStep) {
  // The Victoria Park graph (the iSAM copy), cut to its first 300 poses at run time, with the
  // standard parameters (batch steps at 100 and 200): the estimate and the marginal at every
  // step equal the dense reference's.
  const std::string path = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  io::VictoriaGraphOptions vo;
  vo.max_poses = 300;
  const core::Recording rec = io::loadVictoriaParkGraph(path, vo);
  ASSERT_EQ(rec.steps.size(), 300u);
  batch::Isam16 est({});
  DenseIsam16 dense(100, 1, true);
  double worst_estimate = 0.0, worst_marginal = 0.0;
  runSideBySide(
      rec, &est, &dense, [&](int k, const estimators::SlamState& s, const DenseIsam16& d) {
        const Eigen::VectorXd ref = d.state();
        ASSERT_EQ(s.dim(), ref.size()) << "k = " << k;
        const double gap = stateGap(s, ref);
        worst_estimate = std::max(worst_estimate, gap);
        EXPECT_LT(gap, kAgreement) << "k = " << k;
        if (k % 10 == 0 || k == 299) {  // the marginal's dense inverse costs most: every 10th step
          const Eigen::MatrixXd M = d.marginal();
          const double scale = M.diagonal().maxCoeff();
          const double m = maxAbs(Eigen::MatrixXd(s.cov()) - M) / scale;
          worst_marginal = std::max(worst_marginal, m);
          EXPECT_LT(m, kAgreement) << "k = " << k;
        }
      });
  EXPECT_EQ(est.isamCounters().batch_steps_at, (std::vector<int>{100, 200}));
  RecordProperty("worst_estimate", scientific(worst_estimate));
  RecordProperty("worst_marginal", scientific(worst_marginal));
}

}  // namespace
}  // namespace ocslam
