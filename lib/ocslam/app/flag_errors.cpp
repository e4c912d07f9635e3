#include "ocslam/app/flag_errors.h"

namespace ocslam::app {

core::InputError withHint(const core::InputError& e, const std::string& hint) {
  // The message is what follows the "file:line: " that InputError puts in front of it.
  const std::string what = e.what();
  const std::string prefix = core::InputError(e.file(), e.line(), "").what();
  const std::string message =
      what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
  return core::InputError(e.file(), e.line(), message + hint);
}

}  // namespace ocslam::app
