#include "ocslam/app/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>

#include "ocslam/app/app_main.h"
#include "ocslam/output/version.h"

namespace po = boost::program_options;

namespace ocslam::app {

std::string defaultText(double v) {
  char buf[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

namespace {

/// The value of a numeric option as a double; false for the other types.
bool numericValue(const boost::any& v, double* out) {
  if (const int* i = boost::any_cast<int>(&v))
    *out = *i;
  else if (const double* d = boost::any_cast<double>(&v))
    *out = *d;
  else if (const std::uint64_t* u = boost::any_cast<std::uint64_t>(&v))
    *out = double(*u);
  else if (const unsigned* u = boost::any_cast<unsigned>(&v))
    *out = *u;
  else if (const long* l = boost::any_cast<long>(&v))
    *out = double(*l);
  else
    return false;
  return true;
}

bool isUnsigned(const boost::any& v) {
  return boost::any_cast<std::uint64_t>(&v) || boost::any_cast<unsigned>(&v) ||
         boost::any_cast<unsigned long long>(&v);
}

bool inside(double x, const Cli::Range& r) {
  return (r.lo_open ? x > r.lo : x >= r.lo) && (r.hi_open ? x < r.hi : x <= r.hi);
}

}  // namespace

Cli::Range Cli::atLeast(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, true, ">= " + defaultText(lo)};
}
Cli::Range Cli::positive() {
  return {0, std::numeric_limits<double>::infinity(), true, true, "> 0"};
}
Cli::Range Cli::between(double lo, double hi) {
  return {lo, hi, false, false, "from " + defaultText(lo) + " to " + defaultText(hi)};
}
Cli::Range Cli::probability() {
  return {0, 1, true, true, "a probability strictly between 0 and 1"};
}

Cli& Cli::range(const std::string& option, Range r) {
  ranges_[option] = std::move(r);
  return *this;
}

Cli::Cli(std::string app, std::string synopsis)
    : app_(std::move(app)), synopsis_(std::move(synopsis)) {
  general_.add_options()("help,h", "print this help and exit")(
      "version", "print the program's name and version and exit")(
      "quiet,q", "print no progress messages or notes (warnings and errors only)")(
      "verbose,v", "print debug messages too");
}

Cli& Cli::input(std::string* path, const std::string& help) {
  shared_.add_options()("input,i", po::value(path)->value_name("FILE"), help.c_str());
  return *this;
}

Cli& Cli::format(std::string* name, const std::string& choices) {
  shared_.add_options()("format", po::value(name)->default_value("auto")->value_name("F"),
                        ("format of --input: " + choices + " | auto (detected)").c_str());
  return *this;
}

Cli& Cli::filters(std::string* list, const std::string& default_list, const std::string& help) {
  shared_.add_options()(
      "filters,f", po::value(list)->default_value(default_list)->value_name("LIST"), help.c_str());
  return *this;
}

Cli& Cli::maxPoses(int* n) {
  ranges_["max-poses"] = atLeast(1);
  shared_.add_options()("max-poses", po::value(n)->value_name("N"),
                        "keep only the first N poses (Victoria Park raw: the first N scans)");
  return *this;
}

Cli& Cli::json(std::string* path, const std::string& help) {
  shared_.add_options()("json", po::value(path)->value_name("FILE"), help.c_str());
  return *this;
}

Cli& Cli::outDir(std::string* dir, const std::string& help) {
  shared_.add_options()("out-dir,o", po::value(dir)->value_name("DIR"), help.c_str());
  return *this;
}

Cli& Cli::out(std::string* path, const std::string& help) {
  shared_.add_options()("out", po::value(path)->value_name("FILE"), help.c_str());
  return *this;
}

Cli& Cli::positional(const std::string& name) {
  positional_.add(name.c_str(), -1);
  return *this;
}

Cli& Cli::alias(const std::string& old_spelling, const std::string& new_spelling) {
  aliases_[old_spelling] = new_spelling;
  return *this;
}

std::vector<std::string> Cli::rewriteAliases(int argc, char** argv) const {
  std::vector<std::string> args;
  bool options_end = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") options_end = true;
    if (!options_end && a.size() > 1 && a[0] == '-') {
      for (const auto& [old_spelling, new_spelling] : aliases_) {
        const bool is_short = old_spelling.size() == 2 && old_spelling[1] != '-';
        if (a == old_spelling) {
          a = new_spelling;
        } else if (!is_short && a.rfind(old_spelling + "=", 0) == 0) {
          a = new_spelling + a.substr(old_spelling.size());
        } else if (is_short && a.rfind(old_spelling, 0) == 0) {  // -jFILE
          a = new_spelling + "=" + a.substr(2);
        } else {
          continue;
        }
        break;
      }
    }
    args.push_back(a);
  }
  return args;
}

std::string Cli::help() const {
  std::ostringstream out;
  out << synopsis_ << "\n\n";
  if (!shared_.options().empty()) out << shared_ << "\n";
  if (!own_.options().empty()) out << own_ << "\n";
  out << general_ << "\nThe options every app shares, exit statuses, old spellings: docs/cli.md\n";
  return out.str();
}

bool Cli::parse(int argc, char** argv) {
  po::options_description all;
  all.add(shared_).add(own_).add(general_);
  const po::parsed_options parsed = po::command_line_parser(rewriteAliases(argc, argv))
                                        .options(all)
                                        .positional(positional_)
                                        .run();
  po::store(parsed, vm_);
  if (vm_.count("help")) {
    std::cout << help();
    return false;
  }
  if (vm_.count("version")) {
    std::cout << app_ << " " << output::version() << "\n";
    return false;
  }
  po::notify(vm_);
  checkValues(parsed);
  auto logger = spdlog::get(app_);
  spdlog::set_default_logger(logger ? logger : spdlog::stderr_color_mt(app_));
  if (vm_.count("quiet"))
    spdlog::set_level(spdlog::level::warn);
  else if (vm_.count("verbose"))
    spdlog::set_level(spdlog::level::debug);
  return true;
}

void Cli::checkValues(const po::parsed_options& parsed) const {
  // The text of each value as typed: Boost reads "-1" into an unsigned as 2^64-1.
  for (const po::option& o : parsed.options) {
    if (o.unregistered || o.string_key.empty() || !vm_.count(o.string_key)) continue;
    const std::string name = o.position_key >= 0 ? "a file argument" : "--" + o.string_key;
    const boost::any& v = vm_[o.string_key].value();
    for (const std::string& text : o.value) {
      if (text.empty() &&
          (boost::any_cast<std::string>(&v) || boost::any_cast<std::vector<std::string>>(&v)))
        throw UsageError(name + " is empty (expected a path or value)");
      const std::size_t first = text.find_first_not_of(" \t");
      if (isUnsigned(v) && first != std::string::npos && text[first] == '-')
        throw UsageError(name + " must be a non-negative integer (found " + text + ")");
    }
  }
  for (const auto& [key, value] : vm_) {
    double x = 0;
    if (!numericValue(value.value(), &x)) continue;
    const auto r = ranges_.find(key);
    if (!std::isfinite(x))
      throw UsageError("--" + key + " must be a finite number (found " + defaultText(x) + ")");
    if (r != ranges_.end() && !inside(x, r->second))
      throw UsageError("--" + key + " must be " + r->second.text + " (found " + defaultText(x) +
                       ")");
  }
}

bool Cli::given(const std::string& name) const { return vm_.count(name) && !vm_[name].defaulted(); }

}  // namespace ocslam::app
