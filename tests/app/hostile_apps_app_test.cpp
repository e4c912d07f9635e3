// The hostile-input suite (docs/reliability.md): every category of misuse the reliability
// contract covers, run through the real apps. Each case runs one shell command line in a fresh
// copy of a small fixture folder (a simulated corner log, its MAP reference, an MRCLAM folder,
// a Victoria Park graph and raw folder, replay and Monte-Carlo results and partials) and checks:
//   - the exit status (a case never ends by a signal or a timeout);
//   - the message on stderr (naming the file, and the line where there is one);
//   - that no input changed, no file appeared except the outputs the case allows, and no
//     temporary was left anywhere in the folder;
//   - that stdout holds no "inf" or "nan" (every printed number is finite).
// The counts of cases per category are printed at the end and quoted in docs/reliability.md.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "test_support.h"

namespace ocslam {
namespace {

namespace fs = std::filesystem;
using testing::readFile;
using testing::TempDir;

struct Case {
  std::string name;
  std::string command;  ///< bash, run in the case folder; $B = apps, $C = tests/corpus
  int status;           ///< expected exit status; -1: 0 or 1 (finished, no abort, no usage error)
  std::string message = "";               ///< expected in stderr (empty: not checked)
  std::vector<std::string> outputs = {};  ///< paths the command may create or replace
  std::string setup = "";                 ///< bash run before the inputs are recorded
};

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string appsDir() { return OCSLAM_BIN_DIR; }

/// The fixture, made once: small inputs of every kind and results made by the apps themselves.
const std::string& fixture() {
  static TempDir* dir = nullptr;
  if (!dir) {
    dir = new TempDir();  // kept for the whole test program
    const std::string d = dir->path(), B = appsDir();
    const std::string C = testing::sourceDir() + "/tests/corpus";
    const std::string cmd =
        "cd " + d + " && set -e && " + B +
        "/ocslam-simulate --scenario indoor --loops 1 --out in.clog -q && " + B +
        "/ocslam-map -i in.clog --out ref.ref -q > /dev/null && cp -r " + C +
        "/mrclam/ok-crlf mr && cp -r " + C + "/victoria-raw/ok-crlf vpraw && cp " + C +
        "/victoria-isam/ok-comments.txt vp.graph && " + B +
        "/ocslam-replay -i in.clog -f std-ekf,oc-ekf --json replay.json -q > /dev/null && " + B +
        "/ocslam-montecarlo --scenario table1 --loops 1 --runs 4 --seed 3 -f std-ekf,oc-ekf "
        "--threads 1 --json mc.json -q > /dev/null && " +
        B +
        "/ocslam-montecarlo --scenario table1 --loops 1 --runs 4 --seed 3 -f std-ekf,oc-ekf "
        "--threads 1 --shard 1/2 --partial p1.json -q > /dev/null && " +
        B +
        "/ocslam-montecarlo --scenario table1 --loops 1 --runs 4 --seed 3 -f std-ekf,oc-ekf "
        "--threads 1 --shard 2/2 --partial p2.json -q > /dev/null && "
        "awk '$1==\"TRUTH\"{print $2, $3, $4}' in.clog > gps.txt";
    const auto r = testing::run(cmd);
    if (r.status != 0) ADD_FAILURE() << "fixture: " << r.output;
  }
  return dir->path();
}

/// What a folder holds: path -> type and content (symlinks not followed).
void snapshotInto(const fs::path& root, const fs::path& dir,
                  std::map<std::string, std::string>* s) {
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const fs::path& p = e.path();
    const std::string rel = p.lexically_relative(root).string();
    const fs::file_status st = fs::symlink_status(p);
    if (fs::is_symlink(st)) {
      (*s)[rel] = "link:" + fs::read_symlink(p).string();
    } else if (fs::is_regular_file(st)) {
      struct stat sb {};
      ::lstat(p.c_str(), &sb);
      // Small files by content; large ones (the size-bound cases) by size, inode and mtime.
      (*s)[rel] = sb.st_size <= (1 << 20)
                      ? "file:" + readFile(p.string())
                      : "large:" + std::to_string(sb.st_size) + ":" + std::to_string(sb.st_ino) +
                            ":" + std::to_string(sb.st_mtim.tv_sec) + "." +
                            std::to_string(sb.st_mtim.tv_nsec);
    } else if (fs::is_directory(st)) {
      (*s)[rel] = "dir";
      snapshotInto(root, p, s);
    } else {
      (*s)[rel] = "special";
    }
  }
}

/// What a folder holds: path -> type and content (symlinks not followed).
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> s;
  snapshotInto(dir, dir, &s);
  return s;
}

bool allowed(const std::string& rel, const std::vector<std::string>& outputs) {
  for (const std::string& o : outputs)
    if (rel == o || rel.rfind(o + "/", 0) == 0) return true;
  return false;
}

std::map<std::string, int>& counts() {
  static std::map<std::string, int> c;
  return c;
}

void runCases(const std::string& category, const std::vector<Case>& cases) {
  const std::string fix = fixture();
  const std::string C = testing::sourceDir() + "/tests/corpus";
  for (const Case& k : cases) {
    SCOPED_TRACE(category + " / " + k.name);
    ++counts()[category];
    TempDir dir;
    const std::string d = dir.path();
    ASSERT_EQ(testing::run("cp -a " + fix + "/. " + d).status, 0);
    const std::string env =
        "cd " + d + " && export B=" + appsDir() + " C=" + C + " S=" + testing::sourceDir() + " && ";
    if (!k.setup.empty()) {
      const auto s = testing::run(env + "set -e\n" + k.setup + "\ntrue");
      ASSERT_EQ(s.status, 0) << "setup failed: " << s.output;
    }
    const auto before = snapshot(d);
    // stdout and stderr apart; a hang is status 124 (timeout), never a pass.
    const auto r = testing::run(env + "timeout 60 bash -c " + shellQuote(k.command) +
                                " > .case-stdout 2> .case-stderr; echo status=$?");
    const std::string out = readFile(d + "/.case-stdout"), err = readFile(d + "/.case-stderr");
    fs::remove(d + "/.case-stdout");
    fs::remove(d + "/.case-stderr");
    const std::size_t at = r.output.rfind("status=");
    ASSERT_NE(at, std::string::npos) << r.output;
    const int status = std::stoi(r.output.substr(at + 7));
    if (k.status == -1) {
      EXPECT_TRUE(status == 0 || status == 1) << "status " << status << ", command: " << k.command
                                              << "\nstderr: " << err.substr(0, 2000);
    } else {
      EXPECT_EQ(status, k.status) << "command: " << k.command
                                  << "\nstderr: " << err.substr(0, 2000);
    }
    if (!k.message.empty()) {
      EXPECT_NE(err.find(k.message), std::string::npos)
          << "expected '" << k.message << "' in stderr: " << err.substr(0, 2000);
    }
    EXPECT_LT(err.size(), 20000u) << "stderr is " << err.size() << " bytes";
    static const std::regex non_finite(R"((^|[^A-Za-z])(-?inf|-?nan)([^A-Za-z]|$))",
                                       std::regex::icase);
    EXPECT_FALSE(std::regex_search(out, non_finite)) << "stdout: " << out.substr(0, 3000);
    const auto after = snapshot(d);
    for (const auto& [rel, what] : before)
      if (!allowed(rel, k.outputs)) {
        const auto it = after.find(rel);
        EXPECT_TRUE(it != after.end() && it->second == what) << rel << " changed or removed";
      }
    for (const auto& [rel, what] : after) {
      EXPECT_EQ(rel.find(".ocslam-"), std::string::npos) << "temporary left: " << rel;
      EXPECT_EQ(rel.find(".tmp"), std::string::npos) << "temporary left: " << rel;
      if (!before.count(rel)) {
        EXPECT_TRUE(allowed(rel, k.outputs)) << rel << " appeared (not an allowed output)";
      }
    }
  }
}

const char* kRefused = "refusing to overwrite an input file";

// ---- 1. inputs are never overwritten ------------------------------------------------------

TEST(HostileApps, InputsAreNeverOverwritten) {
  runCases(
      "inputs overwritten",
      {
          {"replay json onto a file of the input folder",
           "$B/ocslam-replay -i mr --json mr/Robot1_Odometry.dat", 1, kRefused},
          {"replay json onto the folder's barcodes",
           "$B/ocslam-replay -i mr --json mr/Barcodes.dat", 1, kRefused},
          {"map out onto a measurement file", "$B/ocslam-map -i mr --out mr/Robot1_Measurement.dat",
           1, kRefused},
          {"observability out onto the landmark file",
           "$B/ocslam-observability -i mr -f std-ekf --out mr/Landmark_Groundtruth.dat", 1,
           kRefused},
          {"observability json onto the ground truth",
           "$B/ocslam-observability -i mr -f std-ekf --json mr/Robot1_Groundtruth.dat", 1,
           kRefused},
          {"replay json onto the raw folder's GPS",
           "$B/ocslam-replay -i vpraw --json vpraw/vp_gps.txt", 1, kRefused},
          {"replay json onto the raw folder's laser",
           "$B/ocslam-replay -i vpraw --json vpraw/vp_laser_trees.txt", 1, kRefused},
          {"replay json onto the input itself", "$B/ocslam-replay -i in.clog --json in.clog", 1,
           kRefused},
          {"the input by another path", "$B/ocslam-replay -i in.clog --json ./mr/../in.clog", 1,
           kRefused},
          {"through a symlink to the input",
           "$B/ocslam-replay -i in.clog --json link.clog",
           1,
           kRefused,
           {},
           "ln -s in.clog link.clog"},
          {"through a hard link to the input",
           "$B/ocslam-replay -i in.clog --json hard.clog",
           1,
           kRefused,
           {},
           "ln in.clog hard.clog"},
          {"onto the reference", "$B/ocslam-replay -i in.clog -r ref.ref --json ref.ref", 1,
           kRefused},
          {"onto the GPS file", "$B/ocslam-replay -i in.clog --gps gps.txt --json gps.txt", 1,
           kRefused},
          {"map onto its input", "$B/ocslam-map -i in.clog --out in.clog", 1, kRefused},
          {"map onto the graph it reads", "$B/ocslam-map -i vp.graph --out vp.graph", 1, kRefused},
          {"table onto the result it reads", "$B/ocslam-table replay.json --out replay.json", 1,
           kRefused},
          {"merge json onto a partial", "$B/ocslam-table --merge p1.json p2.json --json p1.json", 1,
           kRefused},
          {"merge curves onto a partial named like a curve file",
           "$B/ocslam-table --merge p1.json curves/std-ekf_curves.csv -o curves",
           1,
           kRefused,
           {},
           "mkdir curves && cp p2.json curves/std-ekf_curves.csv"},
          {"observability csv onto the corner log",
           "$B/ocslam-observability -i in.clog --csv in.clog", 1, kRefused},
      });
}

// ---- 2. no accepted input aborts a run ----------------------------------------------------

// Numbers at the edges of the accepted ranges (docs/reliability.md, "Value ranges"), through
// every estimator and the smoother, ocslam-map and ocslam-observability.
TEST(HostileApps, NoAcceptedInputAbortsARun) {
  const std::string all = "-f all,isam-like --max-poses 120";
  const auto editLine = [](const std::string& field_awk) {
    return "awk '" + field_awk + "' in.clog > x.clog";
  };
  runCases("aborts",
           {
               {"a range of 1e-6 m",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"CORNER\"&&!d{$4=\"1e-6\";d=1}{print}")},
               {"every range 1e-6 m",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"CORNER\"{$4=\"1e-6\"}{print}")},
               {"a range of 1e6 m",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"CORNER\"&&!d{$4=\"1e6\";d=1}{print}")},
               {"a speed of 1e4 m/s",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"ODOM\"&&!d{$3=\"1e4\";d=1}{print}")},
               {"every speed 1e4 m/s",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"ODOM\"{$3=\"1e4\"}{print}")},
               {"a turn rate of -1e4 rad/s",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"ODOM\"&&!d{$4=\"-1e4\";d=1}{print}")},
               {"a truth x of 1e6 m",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"TRUTH\"&&NR>40&&!d{$3=\"1e6\";d=1}{print}")},
               {"a tiny range sigma",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"CORNER\"&&!d{$6=\"1.5e-154\";d=1}{print}")},
               {"a huge range sigma",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"CORNER\"&&!d{$6=\"1e150\";d=1}{print}")},
               {"a huge speed sigma",
                "$B/ocslam-replay -i x.clog " + all,
                0,
                "",
                {},
                editLine("$1==\"ODOM\"&&!d{$5=\"1e150\";d=1}{print}")},
               {"map of a recording with a 1e-6 m range",
                "$B/ocslam-map -i x.clog --max-poses 120",
                -1,
                "",
                {},
                editLine("$1==\"CORNER\"&&!d{$4=\"1e-6\";d=1}{print}")},
               {"map of a recording with a 1e4 m/s speed",
                "$B/ocslam-map -i x.clog --max-poses 120",
                -1,
                "",
                {},
                editLine("$1==\"ODOM\"&&!d{$3=\"1e4\";d=1}{print}")},
               {"observability with a tiny sigma",
                "$B/ocslam-observability -i x.clog --max-poses 60 -f all",
                0,
                "",
                {},
                editLine("$1==\"CORNER\"{$6=\"1.5e-154\"}{print}")},
               {"observability with 1e4 m/s speeds",
                "$B/ocslam-observability -i x.clog --max-poses 60 -f all",
                -1,
                "",
                {},
                editLine("$1==\"ODOM\"{$3=\"1e4\"}{print}")},
               {"a graph step of 1e6 m",
                "$B/ocslam-replay -i x.graph -f all,isam-like",
                0,
                "",
                {},
                "awk '$1==\"ODOMETRY\"&&!d{$4=\"1e6\";d=1}{print}' vp.graph > x.graph"},
               {"MRCLAM odometry at 1e4 m/s",
                "$B/ocslam-replay -i mr -f all,isam-like",
                0,
                "",
                {},
                "awk '!/^#/&&NF==3&&!d{$2=\"1e4\";d=1}{print}' mr/Robot1_Odometry.dat > o && "
                "mv o mr/Robot1_Odometry.dat"},
           });
}

// ---- 3. device and special outputs --------------------------------------------------------

TEST(HostileApps, DevicesFifosAndSpecialOutputsAreNeverReplaced) {
  const std::string rp = "$B/ocslam-replay -i in.clog -f std-ekf --max-poses 50";
  const std::string name255(255 - 5, 'n');
  runCases(
      "special outputs",
      {
          {"replay json to /dev/null", rp + " --json /dev/null && test -c /dev/null", 0},
          {"replay json to /dev/full", rp + " --json /dev/full; s=$?; test -c /dev/full && exit $s",
           1, "/dev/full: write error"},
          {"map out to /dev/null", "$B/ocslam-map -i in.clog --max-poses 50 --out /dev/null", 0},
          {"map out to /dev/full", "$B/ocslam-map -i in.clog --max-poses 50 --out /dev/full", 1,
           "/dev/full: write error"},
          {"observability json to /dev/null",
           "$B/ocslam-observability -i in.clog -f std-ekf --max-poses 50 --json /dev/null", 0},
          {"observability csv to /dev/full",
           "$B/ocslam-observability -i in.clog -f std-ekf --max-poses 50 --out /dev/full", 1,
           "/dev/full: write error"},
          {"montecarlo json to /dev/full",
           "$B/ocslam-montecarlo --loops 1 --runs 1 -f std-ekf --json /dev/full", 1,
           "/dev/full: write error"},
          {"table out to /dev/full", "$B/ocslam-table replay.json --out /dev/full", 1,
           "/dev/full: write error"},
          {"simulate out to /dev/null",
           "$B/ocslam-simulate --scenario table1 --loops 1 --out /dev/null", 0},
          {"a FIFO nobody reads", rp + " --json fifo", 1, "a FIFO nobody reads", {}, "mkfifo fifo"},
          {"a FIFO with a reader is written in place",
           "(cat fifo > got.json &) ; sleep 0.2; " + rp +
               " --json fifo; s=$?; sleep 0.3; test -p fifo && grep -q filters got.json && exit "
               "$s",
           0,
           "",
           {"got.json"},
           "mkfifo fifo"},
          {"a directory as the output",
           rp + " --json adir",
           1,
           "adir: is a directory",
           {},
           "mkdir adir"},
          {"an output in a missing folder", rp + " --json nosuch/r.json", 1, "nosuch/r.json"},
          {"an output name of 255 bytes",
           rp + " --json " + name255 + ".json",
           0,
           "",
           {name255 + ".json"}},
          {"a symlink output keeps the link",
           rp + " --json link.json && test -L link.json",
           0,
           "",
           {"target.json"},
           "ln -s target.json link.json"},
          {"a symlink to /dev/null",
           rp + " --json null.json && test -L null.json",
           0,
           "",
           {},
           "ln -s /dev/null null.json"},
          {"--out-dir naming a file", rp + " --out-dir replay.json", 1, "replay.json"},
          {"a socket as the output",
           rp + " --json sock",
           1,
           "sock: is a socket",
           {},
           "python3 -c \"import socket; s=socket.socket(socket.AF_UNIX); s.bind('sock')\""},
      });
}

// ---- 4. interrupts ------------------------------------------------------------------------

// Every app, every handled signal: the signal comes while the app works (a long run, sent as
// soon as it has started); it exits 128 + signal, says so, and leaves nothing.
TEST(HostileApps, EveryAppStopsCleanlyOnEverySignal) {
  struct Job {
    std::string app, command, log;
  };
  const std::vector<Job> jobs = {
      {"montecarlo",
       "$B/ocslam-montecarlo --runs 5000 --threads 1 -f std-ekf --json mc2.json -o curves", "runs"},
      {"replay", "$B/ocslam-replay -i big.clog -f full-ukf --json r2.json -o csv", "running"},
      {"map", "$B/ocslam-map -i big.clog --init full-ukf --out r2.ref", "initial guess"},
      {"observability",
       "$B/ocslam-observability -i big.clog -f oc-ekf,std-ekf --every 1 --json o.json", "running"},
      {"simulate", "$B/ocslam-simulate --scenario table1 --loops 3000 --out s.clog", ""},
  };
  std::vector<Case> cases;
  for (const Job& j : jobs)
    for (const auto& [sig, said] :
         std::vector<std::pair<std::string, std::string>>{{"INT", "interrupted (SIGINT)"},
                                                          {"TERM", "terminated (SIGTERM)"},
                                                          {"HUP", "hung up (SIGHUP)"}}) {
      const int code = sig == "INT" ? 130 : sig == "TERM" ? 143 : 129;
      // Started in the background; the signal follows its first log line (or 0.5 s).
      const std::string wait = j.log.empty() ? "sleep 0.5"
                                             : "for i in $(seq 200); do grep -q '" + j.log +
                                                   "' .err && break; sleep 0.05; done; sleep 0.2";
      cases.push_back({j.app + " SIG" + sig,
                       j.command + " 2> .err > /dev/null & p=$!; " + wait + "; kill -" + sig +
                           " $p; wait $p; s=$?; cat .err >&2; rm -f .err; exit $s",
                       code,
                       said,
                       {"curves", "csv"},
                       "mkdir -p curves csv; cp $S/data/indoor.clog big.clog"});
    }
  runCases("interrupts", cases);
}

// ---- 5. paths from data -------------------------------------------------------------------

TEST(HostileApps, NamesFromFilesNeverBecomePaths) {
  std::vector<Case> cases;
  for (const std::string& bad : std::vector<std::string>{
           "../../escaped", "../x", "a/b", "/tmp/abs", "..", ".", "", "UPPER", "name with space",
           std::string(65, 'a'), "tab\tname", "new\nline", "back\\slash", "semi;colon", "dollar$x",
           "star*", "percent%s", "quote\"name"}) {
    const std::string sed =
        "python3 - <<'EOF'\nimport json\nfor f in ('p1.json','p2.json'):\n"
        "    j=json.load(open(f))\n    j['filters'][0]['name']=" +
        nlohmann::json(bad).dump() + "\n    json.dump(j,open(f,'w'))\nEOF";
    cases.push_back({"estimator name " + nlohmann::json(bad).dump(),
                     "$B/ocslam-table --merge p1.json p2.json -o out",
                     2,
                     "p1.json",
                     {"out"},
                     sed + "\nmkdir out"});
  }
  runCases("paths from data", cases);
}

// ---- 6. no silent inf or NaN --------------------------------------------------------------

TEST(HostileApps, NoNumberIsSilentlyInfiniteOrNaN) {
  const auto clog = [](const std::string& awk) { return "awk '" + awk + "' in.clog > x.clog"; };
  const auto ref = [](const std::string& awk) { return "awk '" + awk + "' ref.ref > x.ref"; };
  const std::string range = "is out of range";
  runCases(
      "silent inf/nan",
      {
          {"TRUTH x 1e300",
           "$B/ocslam-replay -i x.clog -f std-ekf",
           2,
           "x.clog:",
           {},
           clog("$1==\"TRUTH\"&&NR>20&&!d{$3=\"1e300\";d=1}{print}")},
          {"TRUTH y -1e7",
           "$B/ocslam-replay -i x.clog -f std-ekf",
           2,
           range,
           {},
           clog("$1==\"TRUTH\"&&NR>20&&!d{$4=\"-1e7\";d=1}{print}")},
          {"TRUTH_CORNER 1e300",
           "$B/ocslam-replay -i x.clog -f std-ekf",
           2,
           range,
           {},
           clog("$1==\"TRUTH_CORNER\"&&!d{$3=\"1e300\";d=1}{print}")},
          {"KNOWN 1e300",
           "$B/ocslam-replay -i x.clog -f std-ekf",
           2,
           range,
           {},
           clog("$1==\"KNOWN\"&&!d{$3=\"1e300\";d=1}{print}")},
          {"MAP POSE x 1e300",
           "$B/ocslam-replay -i in.clog -r x.ref -f std-ekf",
           2,
           "x.ref:",
           {},
           ref("$1==\"POSE\"&&!d{$3=\"1e300\";d=1}{print}")},
          {"MAP LANDMARK y 1e300",
           "$B/ocslam-replay -i in.clog -r x.ref -f std-ekf",
           2,
           range,
           {},
           ref("$1==\"LANDMARK\"&&!d{$4=\"1e300\";d=1}{print}")},
          {"GPS x 1e300",
           "$B/ocslam-replay -i in.clog --gps x.gps -f std-ekf",
           2,
           "x.gps:",
           {},
           "awk 'NR==5{$2=\"1e300\"}{print}' gps.txt > x.gps"},
          {"GPS y 1e7",
           "$B/ocslam-replay -i in.clog --gps x.gps -f std-ekf",
           2,
           range,
           {},
           "awk 'NR==5{$3=\"1e7\"}{print}' gps.txt > x.gps"},
          {"MRCLAM landmark 1e300",
           "$B/ocslam-replay -i mr -f std-ekf",
           2,
           "Landmark_Groundtruth.dat:",
           {},
           "sed -i 's/^6 1.0 0.0/6 1e300 0.0/' mr/Landmark_Groundtruth.dat"},
          {"corner sigma 1e-200",
           "$B/ocslam-observability -i x.clog -f std-ekf",
           2,
           "x.clog:",
           {},
           clog("$1==\"CORNER\"&&!d{$6=\"1e-200\";d=1}{print}")},
          {"ODOM sigma 1e-160",
           "$B/ocslam-observability -i x.clog -f std-ekf",
           2,
           "x.clog:",
           {},
           clog("$1==\"ODOM\"&&!d{$5=\"1e-160\";d=1}{print}")},
          {"graph landmark 1e300",
           "$B/ocslam-replay -i x.graph -f std-ekf",
           2,
           "x.graph:",
           {},
           "awk '$1==\"LANDMARK\"&&!d{$4=\"1e300\";d=1}{print}' vp.graph > x.graph"},
          {"two results with RMSE 1.7e308 average finitely",
           "$B/ocslam-table a.json b.json && $B/ocslam-table --table-format csv a.json b.json",
           0,
           "",
           {},
           "python3 - <<'EOF'\nimport json\nj=json.load(open('replay.json'))\n"
           "for f in j['filters']:\n    f['robot_position_rmse_m']=1.7e308\n"
           "json.dump(j,open('a.json','w'))\njson.dump(j,open('b.json','w'))\nEOF"},
          {"a negative RMSE in a result",
           "$B/ocslam-table a.json",
           2,
           "a.json",
           {},
           "python3 - <<'EOF'\nimport json\nj=json.load(open('replay.json'))\n"
           "j['filters'][0]['robot_position_rmse_m']=-1\njson.dump(j,open('a.json','w'))\nEOF"},
          {"merge with a negative sum of squares",
           "$B/ocslam-table --merge p1.json p2.json",
           2,
           "p1.json",
           {},
           "python3 - <<'EOF'\nimport json\nj=json.load(open('p1.json'))\n"
           "s=j['filters'][0]['accumulator']['sums']['position_sq']\ns[3]=[-5.0]\n"
           "json.dump(j,open('p1.json','w'))\nEOF"},
          {"merge with an infinite special sum",
           "$B/ocslam-table --merge p1.json p2.json",
           2,
           "p1.json",
           {},
           "python3 - <<'EOF'\nimport json\nj=json.load(open('p1.json'))\n"
           "s=j['filters'][0]['accumulator']['sums']['pose_nees']\n"
           "s[2]={'partials':[1.0],'special':'inf'}\njson.dump(j,open('p1.json','w'))\nEOF"},
      });
}

// ---- 7. JSON inputs -----------------------------------------------------------------------

TEST(HostileApps, JsonInputsAreBoundedAndNamed) {
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"a number beyond the double range", "printf '{\"filters\": [], \"input\": 1e400}' > %s"},
      {"a 20 MB digit string",
       "python3 -c \"print('{\\\"input\\\": ' + '9'*20000000 + '}')\" > %s"},
      {"truncated", "head -c 100 replay.json > %s"},
      {"empty", ": > %s"},
      {"an array", "echo '[1,2,3]' > %s"},
      {"deep nesting", "python3 -c \"print('['*100000 + ']'*100000)\" > %s"},
      {"invalid UTF-8", "printf '{\"input\": \"\\xff\\xfe\"}' > %s"},
      {"a NUL byte", "printf '{\"input\": \"a\\0b\"}' > %s"},
      {"larger than the bound", "truncate -s 300M %s"},
      {"a string where a number is expected",
       "sed 's/\"robot_position_rmse_m\": [0-9.e+-]*/\"robot_position_rmse_m\": \"x\"/' "
       "replay.json > %s"},
      {"filters not an array", "echo '{\"input\": \"x\", \"filters\": 3}' > %s"},
      {"a filter without a name", "echo '{\"input\": \"x\", \"filters\": [{}]}' > %s"},
      {"trailing garbage", "cp replay.json %s && echo garbage >> %s"},
      {"a BOM and garbage", "printf '\\xef\\xbb\\xbf{garbage' > %s"},
      {"comments", "echo '{ /* c */ \"input\": \"x\", \"filters\": [] }' > %s"},
  };
  for (const auto& [what, make] : bad) {
    std::string setup = make;
    for (std::size_t p; (p = setup.find("%s")) != std::string::npos;) setup.replace(p, 2, "h.json");
    cases.push_back({"result: " + what, "$B/ocslam-table h.json", 2, "h.json", {}, setup});
    cases.push_back(
        {"partial: " + what, "$B/ocslam-table --merge p1.json h.json", 2, "h.json", {}, setup});
  }
  cases.push_back({"/dev/zero as a result", "$B/ocslam-table /dev/zero", 2, "/dev/zero"});
  cases.push_back({"a FIFO as a partial",
                   "$B/ocslam-table --merge p1.json f.json",
                   2,
                   "f.json",
                   {},
                   "mkfifo f.json"});
  runCases("json inputs", cases);
}

// ---- 8. FIFOs and pipes -------------------------------------------------------------------

TEST(HostileApps, FifosAndPipesAreRefusedAtOnce) {
  const std::string fifo = "is a FIFO or pipe";
  runCases("fifos and pipes",
           {
               {"replay of a FIFO", "$B/ocslam-replay -i f", 2, fifo, {}, "mkfifo f"},
               {"replay of a FIFO as corner-log",
                "$B/ocslam-replay -i f --format corner-log",
                2,
                fifo,
                {},
                "mkfifo f"},
               {"replay of a FIFO as victoria-isam",
                "$B/ocslam-replay -i f --format victoria-isam",
                2,
                fifo,
                {},
                "mkfifo f"},
               {"map of a FIFO", "$B/ocslam-map -i f", 2, fifo, {}, "mkfifo f"},
               {"observability of a FIFO", "$B/ocslam-observability -i f", 2, fifo, {}, "mkfifo f"},
               {"replay of /dev/stdin from a pipe", "cat in.clog | $B/ocslam-replay -i /dev/stdin",
                2, fifo},
               {"replay of a process substitution", "$B/ocslam-replay -i <(cat in.clog)", 2, fifo},
               {"a FIFO reference", "$B/ocslam-replay -i in.clog -r f", 2, fifo, {}, "mkfifo f"},
               {"a FIFO GPS file", "$B/ocslam-replay -i in.clog --gps f", 2, fifo, {}, "mkfifo f"},
               {"a FIFO inside an MRCLAM folder",
                "$B/ocslam-replay -i mr",
                2,
                fifo,
                {},
                "rm mr/Robot1_Odometry.dat && mkfifo mr/Robot1_Odometry.dat"},
               {"a FIFO inside a raw Victoria Park folder",
                "$B/ocslam-replay -i vpraw",
                2,
                fifo,
                {},
                "rm vpraw/vp_gps.txt && mkfifo vpraw/vp_gps.txt"},
               {"a FIFO result", "$B/ocslam-table f", 2, fifo, {}, "mkfifo f"},
               {"/dev/zero as a recording", "$B/ocslam-replay -i /dev/zero", 2, "/dev/zero"},
               {"/dev/null as a recording", "$B/ocslam-map -i /dev/null", 2, "/dev/null"},
               {"a socket as a recording",
                "$B/ocslam-replay -i sock",
                2,
                "sock",
                {},
                "python3 -c \"import socket; s=socket.socket(socket.AF_UNIX); s.bind('sock')\""},
               {"a FIFO partial", "$B/ocslam-table --merge f p1.json", 2, fifo, {}, "mkfifo f"},
           });
}

// ---- 9. references that do not belong to the recording ------------------------------------

TEST(HostileApps, AReferenceOfAnotherRecordingIsRefused) {
  const std::string rp = "$B/ocslam-replay -i in.clog -f std-ekf -r x.ref";
  const auto ref = [](const std::string& awk) { return "awk '" + awk + "' ref.ref > x.ref"; };
  const std::string other = "belongs to another recording";
  runCases("foreign reference",
           {
               {"every POSE time shifted by 1000 s",
                rp,
                2,
                other,
                {},
                ref("$1==\"POSE\"||$1==\"POSE_COV\"{$2=$2+1000}{print}")},
               {"every POSE time shifted by 1 ms",
                rp,
                2,
                other,
                {},
                ref("$1==\"POSE\"||$1==\"POSE_COV\"{$2=$2+0.001}{print}")},
               {"times scaled by two",
                rp,
                2,
                other,
                {},
                ref("$1==\"POSE\"||$1==\"POSE_COV\"{$2=$2*2}{print}")},
               {"the last POSE time moved",
                rp,
                2,
                other,
                {},
                "n=$(grep -c '^POSE ' ref.ref); awk -v n=$n '$1==\"POSE\"{k++; if(k==n) $2=$2+0.5}"
                "{print}' ref.ref > x.ref"},
               {"a middle POSE time moved",
                rp,
                2,
                "x.ref:",
                {},
                "awk '$1==\"POSE\"{k++; if(k==100) $2=$2+0.05}{print}' ref.ref > x.ref"},
               {"a Victoria Park reference on a corner log",
                rp,
                2,
                "POSE records",
                {},
                "$B/ocslam-map -i vp.graph --out x.ref -q > /dev/null"},
               {"a corner-log reference on a Victoria Park graph",
                "$B/ocslam-replay -i vp.graph -f std-ekf -r ref.ref", 2, "POSE records"},
               {"fewer POSE records than steps",
                rp,
                2,
                "POSE records",
                {},
                "awk '$1==\"POSE\"{k++} k<50||$1==\"FORMAT\"{print}' ref.ref > x.ref"},
               {"a reference of a simulation with another time step",
                rp,
                2,
                "POSE records",
                {},
                "$B/ocslam-simulate --scenario indoor --loops 1 --dt 0.5 --out o.clog -q && "
                "$B/ocslam-map -i o.clog --out x.ref -q > /dev/null"},
               {"one POSE record too many",
                rp,
                2,
                "POSE records",
                {},
                "awk '{print} $1==\"POSE\"{last=$0} END{}' ref.ref > x.ref && "
                "grep '^POSE ' ref.ref | tail -1 | awk '{$2=$2+1; print}' >> x.ref"},
               {"the first POSE time moved",
                rp,
                2,
                other,
                {},
                ref("$1==\"POSE\"&&!d{$2=$2-0.5;d=1}{print}")},
               {"times in reverse order",
                rp,
                2,
                "step order",
                {},
                "grep -v '^POSE' ref.ref > x.ref && grep '^POSE ' ref.ref | tac >> x.ref"},
               {"a reference of the first 100 poses on the whole recording",
                rp,
                2,
                "POSE records",
                {},
                "$B/ocslam-map -i in.clog --max-poses 100 --out x.ref -q > /dev/null"},
               {"an MRCLAM reference on a corner log",
                rp,
                2,
                "POSE records",
                {},
                "$B/ocslam-map -i mr --out x.ref -q > /dev/null"},
               {"the reference's own recording with --max-poses is accepted",
                rp + " --max-poses 100",
                0,
                "",
                {},
                "cp ref.ref x.ref"},
           });
}

// ---- 10. command-line values --------------------------------------------------------------

TEST(HostileApps, CommandLineValuesAreChecked) {
  const std::string mc = "$B/ocslam-montecarlo --loops 1 --runs 1 -f std-ekf";
  const std::string rp = "$B/ocslam-replay -i in.clog -f std-ekf --max-poses 50";
  runCases(
      "cli values",
      {
          {"--seed -1", mc + " --seed -1", 2, "--seed must be a non-negative integer"},
          {"--map-seed -5", mc + " --map-seed -5", 2, "--map-seed must be a non-negative integer"},
          {"--loops 0", "$B/ocslam-montecarlo --runs 1 --loops 0", 2, "--loops must be >= 1"},
          {"--loops -3", "$B/ocslam-montecarlo --runs 1 --loops -3", 2, "--loops must be >= 1"},
          {"--runs 0", "$B/ocslam-montecarlo --runs 0", 2, "--runs must be >= 1"},
          {"--threads 0", mc + " --threads 0", 2, "--threads must be"},
          {"--shard empty", mc + " --shard ''", 2, "--shard is empty"},
          {"--shard 3/2", mc + " --shard 3/2 --partial p.json", 2, "shard"},
          {"--json empty", rp + " --json ''", 2, "--json is empty"},
          {"--out-dir empty", rp + " --out-dir ''", 2, "--out-dir is empty"},
          {"--csv-dir empty (old spelling)", mc + " --csv-dir ''", 2, "--out-dir is empty"},
          {"a stray positional argument to replay", rp + " stray", 2, "positional"},
          {"a stray positional argument to montecarlo", mc + " stray", 2, "positional"},
          {"a stray positional argument to map", "$B/ocslam-map -i in.clog stray", 2, "positional"},
          {"a stray positional argument to simulate",
           "$B/ocslam-simulate --scenario table1 --out s.clog stray", 2, "positional"},
          {"an empty estimator in the list", "$B/ocslam-replay -i in.clog -f std-ekf,,oc-ekf", 2,
           "empty item"},
          {"an unknown estimator", "$B/ocslam-replay -i in.clog -f std-ekf,magic", 2, "magic"},
          {"--max-poses 0 in replay", "$B/ocslam-replay -i in.clog --max-poses 0", 2,
           "--max-poses must be >= 1"},
          {"--max-poses 0 in map", "$B/ocslam-map -i in.clog --max-poses 0", 2,
           "--max-poses must be >= 1"},
          {"--gps-max-dt -1", rp + " --gps gps.txt --gps-max-dt -1", 2, "--gps-max-dt must be > 0"},
          {"--gps-max-dt nan", rp + " --gps gps.txt --gps-max-dt nan", 2, "finite"},
          {"--robust-scale inf", "$B/ocslam-map -i in.clog --robust-scale inf", 2, "finite"},
          {"--robust-scale 0", "$B/ocslam-map -i in.clog --robust-scale 0", 2,
           "--robust-scale must be > 0"},
          {"--gate-probability -3 without --gate", rp + " --gate-probability -3", 2,
           "--gate-probability must be a probability"},
          {"--gate-probability 1", rp + " --gate --gate-probability 1", 2,
           "--gate-probability must be a probability"},
          {"--health-interval -1", rp + " --health-interval -1", 2, "--health-interval must be"},
          {"--robot 6", "$B/ocslam-replay -i mr --robot 6", 2, "--robot must be"},
          {"--tolerance 2", "$B/ocslam-observability -i in.clog --tolerance 2", 2,
           "--tolerance must be"},
          {"--every -1", "$B/ocslam-observability -i in.clog --every -1", 2, "--every must be"},
          {"--dt 0", "$B/ocslam-simulate --scenario table1 --dt 0 --out s.clog", 2,
           "--dt must be > 0"},
          {"--seed 1e3", mc + " --seed 1e3", 2, "--seed"},
          {"an empty result file name", "$B/ocslam-table ''", 2, "is empty"},
          {"an unknown option", rp + " --no-such-option", 2, "no-such-option"},
          {"an unknown --format", "$B/ocslam-replay -i in.clog --format g3o", 2, "g3o"},
          {"--align sim3", rp + " --align sim3", 2,
           "--align: the alignment must be none, se2 or first-pose (found 'sim3')"},
          {"--align first-pose against GPS", rp + " --gps gps.txt --align first-pose", 2,
           "first-pose needs a reference with headings"},
          {"--known-landmarks on a corner log", rp + " --known-landmarks 6", 2,
           "apply to MRCLAM inputs only"},
          {"--known-landmarks with a robot id", "$B/ocslam-replay -i mr --known-landmarks 3", 2,
           "--known-landmarks: expected landmark subject ids"},
          {"--known-landmarks not surveyed", "$B/ocslam-replay -i mr --known-landmarks 99", 2,
           "Landmark_Groundtruth.dat: expected landmark subject 99"},
          {"--known-landmarks with an empty item", "$B/ocslam-replay -i mr --known-landmarks 6,,7",
           2, "--known-landmarks"},
          {"--odometry-scale 0,1", "$B/ocslam-replay -i mr --odometry-scale 0,1", 2,
           "--odometry-scale: expected auto or V,W"},
          {"--odometry-scale nan,1", "$B/ocslam-replay -i mr --odometry-scale nan,1", 2,
           "--odometry-scale"},
          {"--odometry-scale auto without the others' Vicon",
           "$B/ocslam-replay -i mr --odometry-scale auto", 2, "expected another robot"},
      });
}

// ---- 11. partials and results read back ---------------------------------------------------

TEST(HostileApps, PartialFieldsAreCheckedStrictly) {
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"version 1.9", "j['version']=1.9"},
      {"version 2 (before the predicted sigmas)", "j['version']=2"},
      {"first_run 0.5", "j['shard']['first_run']=0.5"},
      {"runs 4294967300", "j['study']['runs']=4294967300"},
      {"shard runs -1", "j['shard']['runs']=-1"},
      {"failed_runs -1", "j['filters'][0]['failed_runs']=-1"},
      {"a negative cpu time", "j['filters'][0]['cpu_time_s']=-1.0"},
      {"a negative wall time", "j['wall_time_s']=-3.0"},
      {"threads 0", "j['threads']=0"},
      {"a different health interval", "j['study']['health_interval']=7"},
      {"a different seed", "j['study']['seed']=99"},
      {"duplicate estimator names", "j['filters'][1]['name']=j['filters'][0]['name']"},
      {"per_run out of order",
       "j['filters'][0]['per_run'][0], j['filters'][0]['per_run'][1] = "
       "j['filters'][0]['per_run'][1], j['filters'][0]['per_run'][0]"},
      {"a per_run record missing", "j['filters'][0]['per_run'].pop()"},
      {"failed as a number", "j['filters'][0]['per_run'][0]['failed']=0"},
      {"diverged count disagreeing", "j['filters'][0]['diverged_runs']=1"},
      {"the format name changed", "j['format']='something-else'"},
      {"a string seed", "j['filters'][0]['per_run'][0]['seed']='7'"},
  };
  for (const auto& [what, edit] : edits)
    cases.push_back({what,
                     "$B/ocslam-table --merge p1.json p2.json --json m.json",
                     2,
                     "p",
                     {},
                     "python3 - <<'EOF'\nimport json\nf='p2.json'\nj=json.load(open(f))\n" + edit +
                         "\njson.dump(j,open(f,'w'))\nEOF"});
  cases.push_back({"the same partial twice", "$B/ocslam-table --merge p1.json p1.json", 2, ""});
  cases.push_back({"a result where a partial is expected",
                   "$B/ocslam-table --merge p1.json mc.json", 2, "mc.json"});
  cases.push_back(
      {"a partial where a result is expected", "$B/ocslam-table p1.json", 2, "p1.json"});
  cases.push_back(
      {"a good merge", "$B/ocslam-table --merge p1.json p2.json --json m.json", 0, "", {"m.json"}});
  runCases("partials and results", cases);
}

// ---- 12. table output ---------------------------------------------------------------------

TEST(HostileApps, NamesCannotForgeTableRows) {
  std::vector<Case> cases;
  for (const std::string& name : std::vector<std::string>{
           "a|b", "x\n| forged | row |", "cr\rhere", "\"quoted\"", "comma,name", "tex_&%$#{}~^\\",
           "<b>html</b>", "`code`", "*emph*", "tab\there", "line\u2028sep", "esc\x1b[31m",
           "nul-like\\u0000", "ünïcödé", "next\u0085line"}) {
    const std::string setup =
        "python3 - <<'EOF'\nimport json\nj=json.load(open('replay.json'))\n"
        "j['filters'][0]['name']=" +
        nlohmann::json(name).dump() + "\njson.dump(j,open('a.json','w'))\nEOF";
    // One header, one separator and one row per estimator in Markdown; one header and one line
    // per estimator in CSV; no raw control character anywhere.
    const std::string check =
        "$B/ocslam-table a.json > md && $B/ocslam-table --table-format csv a.json > csv && "
        "$B/ocslam-table --table-format latex a.json > tex && "
        "test $(grep -c '^|' md) -eq 4 && "
        "python3 -c \"import csv,sys; r=list(csv.reader(open('csv', newline=''))); "
        "sys.exit(0 if len(r)==3 else 1)\" && "
        "! grep -qP '[\\x00-\\x08\\x0b-\\x1f\\x7f]' md csv tex && rm md csv tex";
    cases.push_back({"name " + nlohmann::json(name).dump(), check, 0, "", {}, setup});
  }
  runCases("table escaping", cases);
}

// ---- 13. exit statuses --------------------------------------------------------------------

TEST(HostileApps, ExitStatusesFollowTheTaxonomy) {
  runCases(
      "exit statuses",
      {
          {"a missing input", "$B/ocslam-replay -i nosuch.clog", 2, "nosuch.clog:"},
          {"a directory where a file is expected", "$B/ocslam-replay -i mr --format corner-log", 2,
           "mr"},
          {"a symlink loop", "$B/ocslam-replay -i loop", 2, "loop:", {}, "ln -s loop loop"},
          {"a dangling symlink",
           "$B/ocslam-replay -i dangling",
           2,
           "dangling:",
           {},
           "ln -s nowhere dangling"},
          {"a missing reference", "$B/ocslam-replay -i in.clog -r nosuch.ref", 2, "nosuch.ref:"},
          {"a missing GPS file", "$B/ocslam-replay -i in.clog --gps nosuch.txt", 2, "nosuch.txt"},
          {"a missing result", "$B/ocslam-table nosuch.json", 2, "nosuch.json:"},
          {"a malformed line",
           "$B/ocslam-replay -i x.clog",
           2,
           "x.clog:3:",
           {},
           "sed '3s/.*/START zero/' in.clog > x.clog"},
          {"an output refused is an output failure (1)",
           "$B/ocslam-replay -i in.clog --json in.clog", 1, kRefused},
          {"an unwritable output is an output failure (1)",
           "$B/ocslam-replay -i in.clog -f std-ekf --max-poses 20 --json nosuch/x.json", 1,
           "nosuch/x.json"},
          {"bad usage (2)", "$B/ocslam-replay", 2, "--input is required"},
          {"--help (0)", "$B/ocslam-replay --help | grep -q Usage", 0},
          {"--version (0)", "$B/ocslam-map --version | grep -q ocslam-map", 0},
          {"an unknown scenario (2)", "$B/ocslam-montecarlo --scenario nosuch", 2, "nosuch"},
          {"a good run (0)",
           "$B/ocslam-replay -i in.clog -f std-ekf --max-poses 20 --json r.json",
           0,
           "",
           {"r.json"}},
          {"a MAP of a recording without landmark ids (2)", "$B/ocslam-map -i vpraw", 2,
           "victoria-raw"},
      });
}

TEST(HostileApps, ZZCountsPerCategory) {
  // Printed for docs/reliability.md; the other tests of this suite fill the counts when they run
  // in the same process.
  for (const auto& [category, n] : counts()) std::printf("%-22s %3d cases\n", category.c_str(), n);
}

}  // namespace
}  // namespace ocslam
