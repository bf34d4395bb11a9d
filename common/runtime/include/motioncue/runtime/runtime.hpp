// Process runtime for the services: monotonic time, absolute-deadline sleeping, shutdown on
// SIGINT/SIGTERM. No DDS: the bus, the services and their tools share it.
#pragma once

#include <atomic>
#include <cstdint>

namespace motioncue::runtime {

std::int64_t monotonic_ns();
// Sleeps until the CLOCK_MONOTONIC instant t_ns (no drift: deadlines are absolute).
void sleep_until_ns(std::int64_t t_ns);

// Installs SIGINT/SIGTERM handlers that set the flag; stop_requested() polls it.
void install_shutdown_handlers();
bool stop_requested();
// Blocks until stop is requested (checks every 50 ms: a signal handler can notify nothing).
void wait_for_stop();
void request_stop();

}  // namespace motioncue::runtime
