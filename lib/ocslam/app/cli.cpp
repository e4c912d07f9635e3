#include "ocslam/app/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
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
  max_poses_ = n;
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
  po::store(po::command_line_parser(rewriteAliases(argc, argv))
                .options(all)
                .positional(positional_)
                .run(),
            vm_);
  if (vm_.count("help")) {
    std::cout << help();
    return false;
  }
  if (vm_.count("version")) {
    std::cout << app_ << " " << output::version() << "\n";
    return false;
  }
  po::notify(vm_);
  if (max_poses_ && vm_.count("max-poses") && *max_poses_ < 1)
    throw UsageError("--max-poses must be >= 1");
  auto logger = spdlog::get(app_);
  spdlog::set_default_logger(logger ? logger : spdlog::stderr_color_mt(app_));
  if (vm_.count("quiet"))
    spdlog::set_level(spdlog::level::warn);
  else if (vm_.count("verbose"))
    spdlog::set_level(spdlog::level::debug);
  return true;
}

bool Cli::given(const std::string& name) const { return vm_.count(name) && !vm_[name].defaulted(); }

}  // namespace ocslam::app
