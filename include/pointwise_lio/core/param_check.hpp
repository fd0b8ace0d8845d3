// One precondition mechanism for every config struct (core and ROS layer): a failed check
// throws ConfigError naming the parameter, its value and what was expected.
#pragma once

#include <sstream>
#include <string>

#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::core {

template <class T>
void requireParam(bool ok, const std::string& name, const T& value, const char* expected) {
  if (ok) return;
  std::ostringstream msg;
  msg << "parameter '" << name << "' = " << value << " is invalid: expected " << expected;
  throw ConfigError(msg.str());
}

}  // namespace pointwise_lio::core
