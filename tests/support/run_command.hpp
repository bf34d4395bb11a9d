// Runs a command line through /bin/sh and captures its output (stdout and stderr together) and
// exit status. For behaviour tests of the executables.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace motioncue::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

inline CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string bin(const std::string& name) {
  return std::string(MOTIONCUE_BIN_DIR) + "/" + name;
}

inline std::string temp_path(const std::string& stem) {
  return ::testing::TempDir() + "/" + stem + "_" + std::to_string(::getpid());
}

}  // namespace motioncue::test
