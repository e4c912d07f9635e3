// The MAP reference file (docs/formats.md, "MAP reference"): the writer's text
// (output/map_reference_writer.h) written out by hand, and the reader (io/map_reference.h)
// giving back the very numbers that were written.

#include "ocslam/io/map_reference.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ocslam/output/map_reference_writer.h"
#include "test_support.h"

namespace ocslam {
namespace {

io::MapReference handMadeReference() {
  io::MapReference ref;
  io::ReferencePose a;
  a.t = 0.0;
  a.x = core::Pose2(1.0, 0.1, 0.5);
  Eigen::Matrix3d C;
  C << 4.0, 0.25, 0.0, 0.25, 9.0, -0.5, 0.0, -0.5, 0.0625;
  a.cov = C;
  io::ReferencePose b;
  b.t = 1.5;
  b.x = core::Pose2(-2.0, 3.0, -0.5);
  ref.poses = {a, b};
  ref.landmarks[3].p = Eigen::Vector2d(10.0, -20.0);
  ref.landmarks[3].cov = (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 2.0).finished();
  ref.landmarks[7].p = Eigen::Vector2d(1e6, 0.0);
  return ref;
}

TEST(MapReferenceFile, WriterTextIsTheDocumentedRecords) {
  // %.17g: 0.1 needs 17 digits to read back, the others are exact.
  EXPECT_EQ(output::mapReferenceText(handMadeReference(), "two lines\nof comment"),
            "FORMAT ocslam-reference 1\n"
            "# two lines\n"
            "# of comment\n"
            "# POSE t x y phi | POSE_COV t c_xx c_xy c_xphi c_yy c_yphi c_phiphi\n"
            "POSE 0 1 0.10000000000000001 0.5\n"
            "POSE_COV 0 4 0.25 0 9 -0.5 0.0625\n"
            "POSE 1.5 -2 3 -0.5\n"
            "# LANDMARK id x y | LANDMARK_COV id c_xx c_xy c_yy\n"
            "LANDMARK 3 10 -20\n"
            "LANDMARK_COV 3 1 0 2\n"
            "LANDMARK 7 1000000 0\n");
}

TEST(MapReferenceFile, ReaderGivesBackTheWrittenNumbers) {
  testing::TempDir dir;
  const io::MapReference written = handMadeReference();
  output::writeMapReference(written, dir / "ref.txt", "a comment");
  const io::MapReference read = io::loadMapReference(dir / "ref.txt");
  ASSERT_EQ(read.poses.size(), 2u);
  EXPECT_EQ(read.poses[0].t, 0.0);
  EXPECT_EQ(read.poses[0].x, core::Pose2(1.0, 0.1, 0.5));
  ASSERT_TRUE(read.poses[0].cov.has_value());
  EXPECT_EQ(*read.poses[0].cov, *written.poses[0].cov);
  EXPECT_EQ(read.poses[0].line, 4);  // after FORMAT, the comment and the column comment
  EXPECT_EQ(read.poses[1].t, 1.5);
  EXPECT_EQ(read.poses[1].x, core::Pose2(-2.0, 3.0, -0.5));
  EXPECT_FALSE(read.poses[1].cov.has_value());
  EXPECT_EQ(read.poses[1].line, 6);
  ASSERT_EQ(read.landmarks.size(), 2u);
  EXPECT_EQ(read.landmarks.at(3).p, Eigen::Vector2d(10.0, -20.0));
  EXPECT_EQ(*read.landmarks.at(3).cov, (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 2.0).finished());
  EXPECT_EQ(read.landmarks.at(7).p, Eigen::Vector2d(1e6, 0.0));
  EXPECT_FALSE(read.landmarks.at(7).cov.has_value());
}

TEST(MapReferenceFile, WriterRefusesWhatTheFormatCannotHold) {
  io::MapReference decreasing = handMadeReference();
  decreasing.poses[1].t = -1.0;
  EXPECT_THROW(output::mapReferenceText(decreasing), std::invalid_argument);
  io::MapReference negative_id = handMadeReference();
  negative_id.landmarks[-1].p = Eigen::Vector2d::Zero();
  EXPECT_THROW(output::mapReferenceText(negative_id), std::invalid_argument);
  io::MapReference not_finite = handMadeReference();
  not_finite.poses[0].x(0) = std::nan("");
  EXPECT_THROW(output::mapReferenceText(not_finite), std::invalid_argument);
}

}  // namespace
}  // namespace ocslam
