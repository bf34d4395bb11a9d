// Motion-base geometry files (configs/platform/*.yaml).
#pragma once

#include <string>

#include "motioncue/platform/geometry.hpp"

namespace motioncue::config {

// Every key required, unknown keys rejected, then platform::validate(); every error is
// "FILE:LINE: FIELD: message".
platform::Geometry load_geometry(const std::string& path);
platform::Geometry parse_geometry(const std::string& text, const std::string& source);

}  // namespace motioncue::config
