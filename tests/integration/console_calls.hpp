// The instructor console as the integration tests call it: one subcommand per process.
#pragma once

#include <chrono>
#include <string>
#include <thread>

#include "suite_fixture.hpp"

namespace motioncue::test {

inline std::string console(int domain, const std::string& words) {
  return bin("motioncue-console") + " --domain " + std::to_string(domain) + " " + words;
}

// Polls `console status` until its line shows `text`, for up to `timeout`.
inline bool status_shows(int domain, const std::string& text,
                         std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  do {
    if (run_command(console(domain, "status")).output.find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < end);
  return false;
}

}  // namespace motioncue::test
