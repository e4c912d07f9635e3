#include "ocslam/io/map_reference.h"

#include <cstdint>
#include <string_view>

#include "ocslam/core/angles.h"
#include "ocslam/io/line_reader.h"

namespace ocslam::io {
namespace {

/// The parser: one method per record, every failure "file:line: expected ...".
class ReferenceParser {
 public:
  explicit ReferenceParser(const std::string& path) : in_(path) {}

  MapReference parse() {
    if (!in_.next())
      in_.failAtEnd(std::string("expected '") + kMapReferenceFormatLine +
                    "' as the first record, found the end of the file");
    if (!(in_.size() == 3 && in_.token(0) == "FORMAT" && in_.token(1) == "ocslam-reference" &&
          in_.token(2) == "1"))
      in_.fail(std::string("expected '") + kMapReferenceFormatLine + "' as the first record");
    while (in_.next()) {
      const std::string_view tag = in_.token(0);
      if (tag == "POSE") {
        pose();
      } else if (tag == "POSE_COV") {
        poseCov();
      } else if (tag == "LANDMARK") {
        landmark();
      } else if (tag == "LANDMARK_COV") {
        landmarkCov();
      } else {
        in_.fail("expected POSE, POSE_COV, LANDMARK or LANDMARK_COV, found '" +
                 std::string(tag.substr(0, 40)) + "'");
      }
      last_tag_ = std::string(tag);
    }
    if (ref_.poses.empty())
      in_.failAtEnd("expected at least one POSE record, found the end of the file");
    return std::move(ref_);
  }

 private:
  void fields(std::size_t n, const char* record) const {
    if (in_.size() != n)
      in_.fail(std::string("expected ") + record + " (" + std::to_string(n) + " fields), found " +
               std::to_string(in_.size()) + " fields");
  }

  double number(std::size_t i, const char* name) const {
    double v = 0.0;
    if (!parseDouble(in_.token(i), &v))
      in_.fail(std::string("expected a finite number for ") + name + " (field " +
               std::to_string(i + 1) + "), found '" + std::string(in_.token(i).substr(0, 40)) +
               "'");
    return v;
  }

  /// A number within [-limit, limit] (io/line_reader.h value ranges), with LineReader's message.
  double bounded(std::size_t i, const char* name, double limit, const char* unit) const {
    return in_.checkRange(number(i, name), i, name, -limit, limit, unit);
  }

  double variance(std::size_t i, const char* name) const {
    const double v = number(i, name);
    if (v < 0.0) in_.fail(std::string("expected a non-negative variance ") + name);
    return v;
  }

  int id(std::size_t i) const {
    std::int64_t v = 0;
    if (!parseInt(in_.token(i), &v) || v < 0 || v > 2147483647)
      in_.fail("expected a landmark id (integer >= 0), found '" +
               std::string(in_.token(i).substr(0, 40)) + "'");
    return static_cast<int>(v);
  }

  void pose() {
    fields(5, "POSE t x y phi");
    ReferencePose p;
    p.line = in_.lineNumber();
    p.t = bounded(1, "t", kMaxTime, "s");
    p.x = core::Pose2(bounded(2, "x", kMaxCoordinate, "m"), bounded(3, "y", kMaxCoordinate, "m"),
                      number(4, "phi"));
    if (!(p.x(2) >= -core::kPi && p.x(2) <= core::kPi))
      in_.fail("expected phi in [-pi, pi], found " + std::string(in_.token(4)));
    if (!ref_.poses.empty() && p.t < ref_.poses.back().t)
      in_.fail("expected POSE times in step order (non-decreasing), found t " +
               std::string(in_.token(1)) + " after a larger one");
    ref_.poses.push_back(p);
  }

  void poseCov() {
    fields(8, "POSE_COV t c_xx c_xy c_xphi c_yy c_yphi c_phiphi");
    if (last_tag_ != "POSE" || number(1, "t") != ref_.poses.back().t)
      in_.fail("expected POSE_COV right after the POSE record with the same t");
    Eigen::Matrix3d C;
    const double xx = variance(2, "c_xx"), xy = number(3, "c_xy"), xp = number(4, "c_xphi");
    const double yy = variance(5, "c_yy"), yp = number(6, "c_yphi");
    const double pp = variance(7, "c_phiphi");
    C << xx, xy, xp, xy, yy, yp, xp, yp, pp;
    ref_.poses.back().cov = C;
  }

  void landmark() {
    fields(4, "LANDMARK id x y");
    const int i = id(1);
    if (ref_.landmarks.count(i))
      in_.fail("expected each landmark id once, found " + std::to_string(i) + " again");
    ref_.landmarks[i].p =
        Eigen::Vector2d(bounded(2, "x", kMaxCoordinate, "m"), bounded(3, "y", kMaxCoordinate, "m"));
    last_landmark_ = i;
  }

  void landmarkCov() {
    fields(5, "LANDMARK_COV id c_xx c_xy c_yy");
    if (last_tag_ != "LANDMARK" || id(1) != last_landmark_)
      in_.fail("expected LANDMARK_COV right after the LANDMARK record with the same id");
    Eigen::Matrix2d C;
    const double xx = variance(2, "c_xx"), xy = number(3, "c_xy"), yy = variance(4, "c_yy");
    C << xx, xy, xy, yy;
    ref_.landmarks[last_landmark_].cov = C;
  }

  LineReader in_;
  MapReference ref_;
  std::string last_tag_;
  int last_landmark_ = -1;
};

}  // namespace

MapReference loadMapReference(const std::string& path) { return ReferenceParser(path).parse(); }

}  // namespace ocslam::io
