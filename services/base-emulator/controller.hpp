// motioncue-base-emulator's parts: the hobby controller (--template) beside the MOOG base.
#pragma once

#include <string>

#include "motioncue/cli/args.hpp"

namespace motioncue::emulator {

inline constexpr const char* kName = "motioncue-base-emulator";

// A UDP socket bound to "ADDR:PORT"; a usage error or a runtime error naming it.
int bound_socket(const std::string& listen);

// Reads the template driver's bytes from a new pty (--pty LINK) or UDP (--listen), as the
// geometry file's driver.template section describes them: every start string, frame and stop
// string to --record (CSV), bytes that begin none of them counted. Until stopped or --seconds.
int run_controller(const cli::Args& args);

}  // namespace motioncue::emulator
