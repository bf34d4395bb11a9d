#pragma once

#include <stdexcept>
#include <string>

namespace motioncue::config {

// A configuration problem, its message already in the form "FILE:LINE: FIELD: what is wrong".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace motioncue::config
