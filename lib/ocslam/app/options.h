#pragma once
// Command-line parsing every ocslam app shares (header-only: apps link Boost.Program_options,
// the library does not).

#include <boost/program_options.hpp>
#include <iostream>

namespace ocslam::app {

/// Parses argv into `vm` (unknown options and bad values throw, which runMain reports with
/// exit status 2). Prints `desc` and returns false when --help was given.
inline bool parseOptions(int argc, char** argv,
                         const boost::program_options::options_description& desc,
                         boost::program_options::variables_map* vm) {
  boost::program_options::store(boost::program_options::parse_command_line(argc, argv, desc), *vm);
  if (vm->count("help")) {
    std::cout << desc << "\n";
    return false;
  }
  boost::program_options::notify(*vm);
  return true;
}

}  // namespace ocslam::app
