#pragma once
// One input through one loader, and a check of what the loader promises. Shared by the libFuzzer
// targets (fuzz/fuzz_loader.cpp) and the corpus-mutation test (tests/io/malformed_inputs_test.cpp).
//
// The promise of every loader: it either returns data an estimator can use -- finite numbers,
// strictly increasing step times with finite steps between them, covariances that are finite,
// symmetric and positive definite with normal (not subnormal) variances -- or it throws
// core::InputError naming the input file (or its folder) and a line within it (0 for the whole
// file). Any other outcome is a finding: runInput returns its description, or an exception
// other than core::InputError escapes.
//
// Folder formats (Victoria Park raw, MRCLAM): the first byte of the input chooses the file it
// replaces; the other files of the folder are the tiny valid ones below.
//
// The JSON readers of ocslam-table (results, partials) promise a little more and are checked
// by fuzz/json_fuzz.h.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "json_fuzz.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/dataset.h"
#include "ocslam/io/json_file.h"
#include "ocslam/io/map_reference.h"

namespace ocslam::fuzz {

enum class Target {
  kCornerLog,
  kVictoriaIsam,
  kVictoriaRaw,
  kMrclam,
  kReference,
  kResults,
  kPartial,
  kG2o
};

inline constexpr Target kTargets[] = {
    Target::kCornerLog, Target::kVictoriaIsam, Target::kVictoriaRaw, Target::kMrclam,
    Target::kReference, Target::kResults,      Target::kPartial,     Target::kG2o};

/// True for the JSON readers of ocslam-table (fuzz/json_fuzz.h).
inline bool isJsonTarget(Target t) { return t == Target::kResults || t == Target::kPartial; }

/// The corpus folder name: corner-log, victoria-isam, victoria-raw, mrclam, reference, results,
/// partial, g2o.
inline const char* targetName(Target t) {
  switch (t) {
    case Target::kCornerLog:
      return "corner-log";
    case Target::kVictoriaIsam:
      return "victoria-isam";
    case Target::kVictoriaRaw:
      return "victoria-raw";
    case Target::kMrclam:
      return "mrclam";
    case Target::kReference:
      return "reference";
    case Target::kResults:
      return "results";
    case Target::kPartial:
      return "partial";
    case Target::kG2o:
      return "g2o";
  }
  return "?";
}

/// A file of a folder format and the tiny valid content it has when it is not being fuzzed.
struct FolderFile {
  const char* name;
  const char* valid;
};

inline const std::vector<FolderFile>& victoriaRawFiles() {
  static const std::vector<FolderFile> files = {
      {"vp_odometry.txt", "21.0 0 0.0\n21.025 1.0 0.01\n21.05 1.1 0.02\n21.1 1.2 0.01\n"},
      {"vp_laser_trees.txt", "21.0 1 10.0 1.5 0.3\n21.05 0\n21.1 2 10.5 1.55 0.3 20.0 0.8 0.5\n"},
      {"vp_gps.txt", "21.0 -67.6 -41.7\n21.2 -67.5 -41.6\n"},
  };
  return files;
}

inline const std::vector<FolderFile>& mrclamFiles() {
  static const std::vector<FolderFile> files = {
      {"Barcodes.dat", "1 5\n2 14\n6 63\n7 81\n"},
      {"Landmark_Groundtruth.dat", "6 1.0 0.0 0.001 0.001\n7 0.0 2.0 0 0\n"},
      {"Robot1_Odometry.dat", "10.000 0.1 0.0\n10.500 0.1 0.2\n11.000 0.0 0.0\n"},
      {"Robot1_Measurement.dat", "10.250 63 1.0 0.1\n10.250 81 2.0 1.5\n10.500 14 1.5 0.2\n"},
      {"Robot1_Groundtruth.dat", "9.990 0.0 0.0 0.1\n10.600 0.1 0.0 0.2\n11.010 0.2 0.0 0.3\n"},
  };
  return files;
}

inline void writeBytes(const std::string& path, std::string_view bytes) {
  // A new file each time: truncating and rewriting an existing one makes ext4 flush it on close
  // (auto_da_alloc), which costs milliseconds per input.
  std::remove(path.c_str());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The folder the inputs are written to: <dir>/input.clog, <dir>/input.txt, <dir>/input.ref,
/// <dir>/input.g2o,
/// and the folders <dir>/raw/ and <dir>/mrclam/, which hold the valid files except the one the
/// current input replaces.
class Workspace {
 public:
  explicit Workspace(std::string dir) : dir_(std::move(dir)) {
    for (const char* sub : {"/raw", "/mrclam"}) {
      std::filesystem::create_directories(dir_ + sub);
      const auto& files = std::string(sub) == "/raw" ? victoriaRawFiles() : mrclamFiles();
      for (const FolderFile& f : files) writeBytes(dir_ + sub + "/" + f.name, f.valid);
    }
  }
  const std::string& dir() const { return dir_; }

  /// Writes `content` as file `which` of the folder format and restores the file the previous
  /// input replaced (rewriting only what changes keeps the fuzzers fast); returns its path.
  std::string replace(bool raw, std::size_t which, std::string_view content) {
    const std::vector<FolderFile>& files = raw ? victoriaRawFiles() : mrclamFiles();
    const std::string folder = dir_ + (raw ? "/raw/" : "/mrclam/");
    std::size_t& last = raw ? last_raw_ : last_mrclam_;
    if (last != which && last < files.size())
      writeBytes(folder + files[last].name, files[last].valid);
    last = which;
    writeBytes(folder + files[which].name, content);
    return folder + files[which].name;
  }

 private:
  std::string dir_;
  std::size_t last_raw_ = 0, last_mrclam_ = 0;
};

// ---- checks -------------------------------------------------------------------------------

/// "" if C is an n x n finite, symmetric, positive-definite matrix whose diagonal is normal
/// (>= DBL_MIN: its inverse is finite); else what is wrong, prefixed by `what`.
template <typename Matrix>
std::string checkCovariance(const Matrix& C, int n, const std::string& what) {
  if (C.rows() != n || C.cols() != n)
    return what + " is not " + std::to_string(n) + "x" + std::to_string(n);
  if (!C.allFinite()) return what + " is not finite";
  const Eigen::MatrixXd M = C;
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * M.cwiseAbs().maxCoeff())
    return what + " is not symmetric";
  for (int i = 0; i < n; ++i)
    if (!(M(i, i) >= DBL_MIN)) return what + " has a variance that is not a normal positive number";
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return what + " is not positive definite";
  return "";
}

/// "" if the recording keeps the loader's promise (see the top of this file).
inline std::string checkRecording(const core::Recording& rec) {
  if (!rec.motion || !rec.measurement) return "recording without a motion or measurement model";
  if (rec.steps.empty()) return "recording without steps";
  if (!rec.start.allFinite()) return "start pose is not finite";
  std::string bad = checkCovariance(rec.start_cov, 3, "start_cov");
  if (!bad.empty()) return bad;
  const int nc = rec.motion->controlDim(), nz = rec.measurement->dim();
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& s = rec.steps[k];
    const std::string at = "step " + std::to_string(k) + ": ";
    if (!std::isfinite(s.t)) return at + "time is not finite";
    if (k > 0) {
      const double dt = s.t - rec.steps[k - 1].t;
      if (!(dt > 0.0) || !std::isfinite(dt))
        return at + "time does not increase by a finite positive step";
    }
    if (s.control.size() != nc || !s.control.allFinite()) return at + "control is not finite";
    bad = checkCovariance(s.Q, nc, at + "Q");
    if (!bad.empty()) return bad;
    for (const core::Observation& o : s.observations) {
      if (o.landmark_id < -1) return at + "landmark id below -1";
      if (o.z.size() != nz || !o.z.allFinite()) return at + "measurement is not finite";
      bad = checkCovariance(o.R, nz, at + "R");
      if (!bad.empty()) return bad;
      if (o.line < 0) return at + "negative source line";
    }
  }
  if (!rec.truth.empty() && rec.truth.size() != rec.steps.size())
    return "truth has a different length than the steps";
  for (const core::Pose2& x : rec.truth)
    if (!x.allFinite()) return "truth pose is not finite";
  for (const auto& [id, p] : rec.truth_landmarks)
    if (id < 0 || !p.allFinite()) return "truth landmark " + std::to_string(id) + " is invalid";
  for (const auto& [id, k] : rec.known) {
    const double var = k.sigma * k.sigma;
    if (id < 0 || !k.p.allFinite() || !(var >= DBL_MIN) || !std::isfinite(var))
      return "known landmark " + std::to_string(id) + " is invalid";
  }
  return "";
}

inline std::string checkReference(const io::MapReference& ref) {
  if (ref.poses.empty()) return "reference without poses";
  for (std::size_t k = 0; k < ref.poses.size(); ++k) {
    const io::ReferencePose& p = ref.poses[k];
    const std::string at = "reference pose " + std::to_string(k) + ": ";
    if (!std::isfinite(p.t) || !p.x.allFinite()) return at + "not finite";
    if (k > 0 && p.t < ref.poses[k - 1].t) return at + "time decreases";
    if (!(p.x(2) >= -core::kPi && p.x(2) <= core::kPi)) return at + "phi outside [-pi, pi]";
    if (p.cov && (!p.cov->allFinite() || !(p.cov->diagonal().array() >= 0.0).all()))
      return at + "covariance is not finite with a non-negative diagonal";
  }
  for (const auto& [id, l] : ref.landmarks) {
    if (id < 0 || !l.p.allFinite()) return "reference landmark " + std::to_string(id) + " invalid";
    if (l.cov && (!l.cov->allFinite() || !(l.cov->diagonal().array() >= 0.0).all()))
      return "reference landmark " + std::to_string(id) + ": covariance is invalid";
  }
  return "";
}

inline std::string checkDataset(const io::Dataset& d) {
  std::string bad = checkRecording(d.recording);
  if (!bad.empty()) return bad;
  for (std::size_t k = 0; k < d.gps.size(); ++k) {
    if (!std::isfinite(d.gps[k].t) || !std::isfinite(d.gps[k].x) || !std::isfinite(d.gps[k].y))
      return "GPS fix is not finite";
    if (k > 0 && !(d.gps[k].t > d.gps[k - 1].t)) return "GPS times do not increase";
  }
  return "";
}

/// "" if `e` names `file` (or another file of `folder`, or the folder itself) and a line within
/// `content` (the line after the last one for errors at the end of the file).
inline std::string checkInputError(const core::InputError& e, const std::string& file,
                                   std::string_view content, const std::string& folder = "") {
  const std::string what = e.what();
  const std::string prefix =
      e.line() > 0 ? e.file() + ":" + std::to_string(e.line()) + ": " : e.file() + ": ";
  if (what.compare(0, prefix.size(), prefix) != 0 || what.size() <= prefix.size())
    return "InputError message does not start with 'file:line: ': " + what;
  if (e.file() == file) {
    std::size_t newlines = 0;
    for (char c : content) newlines += c == '\n';
    if (e.line() < 0 || static_cast<std::size_t>(e.line()) > newlines + 2)
      return "InputError names line " + std::to_string(e.line()) + " of a file with " +
             std::to_string(newlines) + " newlines: " + what;
    return "";
  }
  if (!folder.empty() && e.file().compare(0, folder.size(), folder) == 0) return "";
  return "InputError names '" + e.file() + "', not the input '" + file + "': " + what;
}

// ---- one input ----------------------------------------------------------------------------

namespace detail {

inline std::string loadFile(const std::string& path, io::DatasetFormat format,
                            std::string_view content, const io::DatasetOptions& options = {}) {
  try {
    return checkDataset(io::loadDataset(path, format, options));
  } catch (const core::InputError& e) {
    return checkInputError(e, path, content);
  }
}

}  // namespace detail

/// Runs `data` through the loader of `target` (format detection included, as the apps do it).
/// Returns "" when the loader kept its promise, else the broken promise. Exceptions other than
/// core::InputError propagate (they are findings too).
inline std::string runInput(Target target, Workspace& ws, const std::uint8_t* data,
                            std::size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  std::string bad;
  switch (target) {
    case Target::kCornerLog: {
      const std::string path = ws.dir() + "/input.clog";
      writeBytes(path, in);
      try {
        io::detectDatasetFormat(path);
      } catch (const core::InputError& e) {
        bad = checkInputError(e, path, in);
      }
      if (bad.empty()) bad = detail::loadFile(path, io::DatasetFormat::kCornerLog, in);
      break;
    }
    case Target::kVictoriaIsam: {
      const std::string path = ws.dir() + "/input.txt";
      writeBytes(path, in);
      io::DatasetOptions options;
      bad = detail::loadFile(path, io::DatasetFormat::kVictoriaIsam, in, options);
      options.victoria_graph.noise = io::NoiseFormat::SqrtInformation;
      if (bad.empty()) bad = detail::loadFile(path, io::DatasetFormat::kVictoriaIsam, in, options);
      options.victoria_graph.max_poses = 2;
      if (bad.empty()) bad = detail::loadFile(path, io::DatasetFormat::kVictoriaIsam, in, options);
      break;
    }
    case Target::kG2o: {
      const std::string path = ws.dir() + "/input.g2o";
      writeBytes(path, in);
      try {
        io::detectDatasetFormat(path);
      } catch (const core::InputError& e) {
        bad = checkInputError(e, path, in);
      }
      if (bad.empty()) bad = detail::loadFile(path, io::DatasetFormat::kG2o, in);
      break;
    }
    case Target::kVictoriaRaw:
    case Target::kMrclam: {
      const bool raw = target == Target::kVictoriaRaw;
      const std::vector<FolderFile>& files = raw ? victoriaRawFiles() : mrclamFiles();
      const std::size_t which = size > 0 ? data[0] % files.size() : 0;
      if (size > 0) in.remove_prefix(1);
      const std::string dir = ws.dir() + (raw ? "/raw" : "/mrclam");
      const std::string path = ws.replace(raw, which, in);
      io::DatasetOptions options;
      for (int pass = 0; pass < 2 && bad.empty(); ++pass) {
        if (pass == 1) {  // options a caller may set: truncation, and MRCLAM's gap splitting
          options.victoria_raw.max_scans = 2;
          options.mrclam.max_poses = 50;
          options.mrclam.max_pose_gap = 0.1;
        }
        try {
          bad = checkDataset(io::loadDataset(
              dir, raw ? io::DatasetFormat::kVictoriaRaw : io::DatasetFormat::kMrclam, options));
        } catch (const core::InputError& e) {
          bad = checkInputError(e, path, in, dir);
        }
      }
      break;
    }
    case Target::kReference: {
      const std::string path = ws.dir() + "/input.ref";
      writeBytes(path, in);
      try {
        bad = checkReference(io::loadMapReference(path));
      } catch (const core::InputError& e) {
        bad = checkInputError(e, path, in);
      }
      break;
    }
    case Target::kResults:
    case Target::kPartial: {
      const bool results = target == Target::kResults;
      const std::vector<std::string_view> contents = splitFiles(in);
      std::vector<std::string> paths;
      for (std::size_t i = 0; i < contents.size(); ++i) {
        paths.push_back(ws.dir() + (results ? "/result-" : "/partial-") + std::to_string(i) +
                        ".json");
        writeBytes(paths.back(), contents[i]);
      }
      try {
        if (results) {
          std::vector<std::pair<std::string, nlohmann::json>> parsed;
          for (const std::string& p : paths) parsed.emplace_back(p, io::loadJsonFile(p));
          bad = checkResultTable(output::aggregateResults(parsed));
        } else {
          bad = checkMergedStudy(output::mergePartials(paths));
        }
      } catch (const core::InputError& e) {
        bad = checkJsonInputError(e, paths, contents);
      }
      break;
    }
  }
  return bad;
}

}  // namespace ocslam::fuzz
