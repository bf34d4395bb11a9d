// What every motioncue service shares: the common options (--domain, --config, --qos,
// --transport), the participant built from them, and main()'s error handling and exit codes
// (0 done, 1 bad configuration (a file, or a value from --config's file) or runtime failure, 2
// bad usage).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/cli/args.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/service/realtime.hpp"  // every service is real-time capable

namespace motioncue::service {

// The installed or source configs/ directory (MOTIONCUE_CONFIG_DIR overrides), for defaults.
std::string config_dir();

// The participant's options from the common options. Refuses (cli::UsageError) to run without
// --security where security is required (--require-security, or MOTIONCUE_REQUIRE_SECURITY=1).
bus::ParticipantOptions participant_options(const cli::Args& args, const std::string& name);

// Where security is required (--require-security, or MOTIONCUE_REQUIRE_SECURITY=1) and no
// --security is given: a cli::UsageError saying so. participant_options() calls it.
void refuse_unsecured(const cli::Args& args);

// A --peers-file: one IPv4 address a line, blank lines and # comments ignored, each address
// once. cli::FileError naming the file and line of the first bad one, or a file naming none.
std::vector<std::string> read_peers_file(const std::string& path);

// Fast DDS 2.9.1 has no secure discovery server (2.10 brought it): every client of one with
// security on aborts on an assertion (SecurityManager::encode_rtps_message). So --security with
// --discovery-server is refused (Args::fail), naming --peers, before any participant exists.
void refuse_secure_discovery_server(const cli::Args& args);

// The security role an executable takes by default: motioncue-console and motioncue-suite
// "instructor", motioncue-record "recorder", every other motioncue-NAME "NAME".
std::string default_role(const std::string& executable);

// Declares the common options, parses, applies --config, runs. Prints "NAME: message" on
// errors. `run` returns the exit code.
int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run);
// The same with --check doing what the service does before its participant: `check` loads and
// validates every file and value run() would (the same functions), throwing what run() throws.
using Check = std::function<void(const cli::Args&)>;
int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run, const Check& check);

// The nominal loop step from --rate (HZ, > 0), s.
double nominal_step(const cli::Args& args);

// The directory of the running executable (launchers find the services next to themselves).
std::string own_dir();

// A new stream epoch (Header.epoch): random, never 0.
std::uint64_t new_epoch();

// Printed once the service's DDS entities exist: tests and launchers wait for it.
void announce_ready(const std::string& name);

}  // namespace motioncue::service
