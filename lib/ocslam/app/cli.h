#pragma once
// The command line every ocslam app shares (docs/cli.md): one option vocabulary with one
// meaning in every app, hidden aliases for the spellings of 0.1, --help, --version, and the
// logging convention (logs to stderr, results to stdout; -q silences logs, -v adds debug).
//
//   -i/--input FILE     the recording             --format F      its format (auto: detected)
//   -f/--filters LIST   the estimators            --max-poses N   the first N poses only
//   --json FILE         the results as JSON       -o/--out-dir D  the folder of CSV outputs
//   --out FILE          a single output file      -q/--quiet, -v/--verbose, --version, -h/--help

#include <boost/program_options.hpp>
#include <map>
#include <string>
#include <vector>

namespace ocslam::app {

/// A number as a --help default shows it: the shortest text that reads back as `v` ("0.1").
std::string defaultText(double v);

class Cli {
 public:
  /// `app`: the executable's name; `synopsis`: the description and usage lines of --help.
  Cli(std::string app, std::string synopsis);

  /// The app's own options (shown under "Options", after the shared ones).
  boost::program_options::options_description_easy_init add() { return own_.add_options(); }

  // The shared vocabulary; each adds the option with its one meaning (docs/cli.md).
  Cli& input(std::string* path, const std::string& help);
  Cli& format(std::string* name, const std::string& choices);  ///< default "auto"
  Cli& filters(std::string* list, const std::string& default_list, const std::string& help);
  Cli& maxPoses(int* n);  ///< stays -1 unless given; checked >= 1
  Cli& json(std::string* path, const std::string& help);
  Cli& outDir(std::string* dir, const std::string& help);
  Cli& out(std::string* path, const std::string& help);
  /// Arguments without an option name go to `name` (a string vector option of the app).
  Cli& positional(const std::string& name);
  /// A hidden alias: `old_spelling` (e.g. "-j", "--csv-dir") is read as `new_spelling`.
  Cli& alias(const std::string& old_spelling, const std::string& new_spelling);

  /// The values a numeric option accepts, checked by parse() whenever the option is given (and
  /// for its default): [lo, hi], with either end open. Integers and doubles alike.
  struct Range {
    double lo, hi;
    bool lo_open = false, hi_open = false;
    std::string text;  ///< what is expected, e.g. "> 0"
  };
  static Range atLeast(double lo);             ///< [lo, inf)
  static Range positive();                     ///< (0, inf)
  static Range between(double lo, double hi);  ///< [lo, hi]
  static Range probability();                  ///< (0, 1)
  Cli& range(const std::string& option, Range r);

  /// Parses argv; prints --help or --version to stdout and returns false for them. Otherwise
  /// sets up logging (spdlog to stderr; warnings only with -q, debug with -v) and returns
  /// true. Bad usage throws (runMain: exit status 2), and so does, for every option given: an
  /// empty value (`--json ""`), a negative number for an unsigned option (`--seed -1`, which
  /// would wrap), a number that is not finite, and a value outside its range().
  bool parse(int argc, char** argv);

  bool given(const std::string& name) const;  ///< given on the command line (not a default)
  const boost::program_options::variables_map& values() const { return vm_; }
  const std::string& app() const { return app_; }
  std::string help() const;  ///< the --help text

 private:
  std::vector<std::string> rewriteAliases(int argc, char** argv) const;
  void checkValues(const boost::program_options::parsed_options& parsed) const;

  std::string app_, synopsis_;
  boost::program_options::options_description shared_{"Common options"};
  boost::program_options::options_description own_{"Options"};
  boost::program_options::options_description general_{"General options"};
  boost::program_options::positional_options_description positional_;
  std::map<std::string, std::string> aliases_;
  boost::program_options::variables_map vm_;
  std::map<std::string, Range> ranges_;
};

}  // namespace ocslam::app
