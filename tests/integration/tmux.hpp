// A terminal program driven as a person would: a tmux server of the test's own.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "run_command.hpp"

namespace motioncue::test {

// A tmux server of the test's own (its own socket), killed at the end.
class Tmux {
 public:
  Tmux(const std::string& command, int cols = 200, int rows = 50)
      : sock_("motioncue_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++)) {
    const auto r = run_command(tmux("new-session -d -s s -x " + std::to_string(cols) + " -y " +
                                    std::to_string(rows) + " '" + command + "'"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  ~Tmux() { run_command(tmux("kill-server")); }
  std::string screen() { return run_command(tmux("capture-pane -p -t s")).output; }
  void keys(const std::string& k) { run_command(tmux("send-keys -t s " + k)); }
  void type(const std::string& text) { keys("-l '" + text + "'"), keys("Enter"); }
  bool wait_for(const std::string& text, std::chrono::seconds timeout) {
    return until([&] { return screen().find(text) != std::string::npos; }, timeout);
  }
  bool wait_in_history(const std::string& text, std::chrono::seconds timeout) {
    return until([&] { return history().find(text) != std::string::npos; }, timeout);
  }
  bool wait_for_first_line_within(std::size_t cols, std::chrono::seconds timeout) {
    return until(
        [&] {
          const std::string l = first_line();
          return l.size() <= cols && l.find("MOTION") != std::string::npos;
        },
        timeout);
  }
  bool wait_gone(const std::string& text, std::chrono::seconds timeout) {
    return until([&] { return screen().find(text) == std::string::npos; }, timeout);
  }
  // tmux's record that the program rang the terminal bell.
  bool bell() {
    return run_command(tmux("display -p -t s '#{window_bell_flag}'")).output.find('1') !=
           std::string::npos;
  }
  std::string first_line() {
    const std::string s = screen();
    return s.substr(0, s.find('\n'));
  }
  // The whole scrollback and screen, oldest first.
  std::string history() { return run_command(tmux("capture-pane -p -S - -t s")).output; }
  void resize(int cols, int rows) {
    run_command(
        tmux("resize-window -t s -x " + std::to_string(cols) + " -y " + std::to_string(rows)));
  }
  // What the program writes, raw, appended to `file` from now on.
  void pipe_to(const std::string& file) {
    run_command(tmux("pipe-pane -o -t s 'cat >> " + file + "'"));
  }

 private:
  // Polls `done` every 50 ms until it holds or `timeout` passes.
  static bool until(const std::function<bool()>& done, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    do {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    } while (std::chrono::steady_clock::now() < end);
    return false;
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::string tmux(const std::string& args) { return "tmux -L " + sock_ + " " + args; }
  std::string sock_;
};

}  // namespace motioncue::test
