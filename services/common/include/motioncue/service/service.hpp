// What every motioncue service shares: the common options (--domain, --config, --qos,
// --transport), the participant built from them, and main()'s error handling and exit codes
// (0 done, 1 bad configuration or runtime failure, 2 bad usage).
#pragma once

#include <functional>
#include <string>

#include "motioncue/cli/args.hpp"
#include "motioncue/dds/participant.hpp"

namespace motioncue::service {

// The installed or source configs/ directory (MOTIONCUE_CONFIG_DIR overrides), for defaults.
std::string config_dir();

bus::ParticipantOptions participant_options(const cli::Args& args, const std::string& name);

// Declares the common options, parses, applies --config, runs. Prints "NAME: message" on
// errors. `run` returns the exit code.
int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run);

// SCHED_FIFO for the calling (loop) thread, after the participant exists: Fast DDS threads
// inherit the creator's class, so only the loop thread is raised. Warns and goes on without.
void raise_loop_priority(const std::string& name, int priority = 80);

// Printed once the service's DDS entities exist: tests and launchers wait for it.
void announce_ready(const std::string& name);

}  // namespace motioncue::service
