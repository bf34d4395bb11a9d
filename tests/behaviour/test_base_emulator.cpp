// motioncue-base-emulator over UDP on loopback, driven as a host drives a MOOG base: comms,
// START until ENGAGED, positions, then silence (its watchdog); an injected fault; the record.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "motioncue/platform/moog6dof2000e.hpp"
#include "motioncue/service/child_process.hpp"
#include "run_command.hpp"

namespace motioncue::test {
namespace {

namespace moog = platform::moog;

// The host's socket: a command sent, the base's answer read (within 100 ms).
class Host {
 public:
  explicit Host(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to_.sin_addr);
  }
  ~Host() { ::close(fd_); }
  std::optional<moog::Response> send(moog::Command w, float surge = 0) {
    moog::CommandPacket c;
    c.word = w;
    c.value = moog::Envelope{}.neutral;
    c.value[3] = surge;
    const auto d = moog::encode(c);
    ::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) return std::nullopt;
    std::uint8_t buf[64];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? moog::decode(buf, static_cast<std::size_t>(n)) : std::nullopt;
  }
  // Sends `w` at 60 Hz until the answer's state is `want` (true) or `seconds` pass (false).
  bool until(moog::Command w, moog::State want, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      const auto r = send(w);
      if (r && r->state == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    return false;
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

service::Child emulator(int port, const std::string& dir, std::vector<std::string> extra) {
  std::vector<std::string> argv{bin("motioncue-base-emulator"),
                                "--listen",
                                "127.0.0.1:" + std::to_string(port),
                                "--engage-s",
                                "1",
                                "--park-s",
                                "0.5",
                                "--record",
                                dir + "/frames.csv"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return service::Child(argv, dir + "/emulator.log");
}

TEST(BaseEmulator, EngagesFollowsAndItsWatchdogFaultsASilentHost) {
  const std::string dir = temp_path("base_emulator");
  run_command("mkdir -p " + dir);
  // A watchdog of 0.5 s: a loaded test machine may hold this thread up past the base's 0.1 s.
  service::Child e = emulator(6100, dir, {"--watchdog-s", "0.5"});
  ASSERT_TRUE(e.wait_for("listening", std::chrono::seconds(10))) << e.output();
  Host h(6100);
  ASSERT_TRUE(h.until(moog::Command::kDofMode, moog::State::kIdle, 2)) << "no comms";
  ASSERT_TRUE(h.until(moog::Command::kStart, moog::State::kEngaged, 3)) << "did not engage";
  std::optional<moog::Response> r;
  for (int k = 0; k < 60; ++k) {
    if (auto got = h.send(moog::Command::kNewPosition, 0.05f)) r = got;
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
  }
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, moog::State::kEngaged) << moog::fault_names(r->faults);
  EXPECT_NEAR(r->feedback[3], 0.05f, 0.005) << "it follows";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // silence: past its watchdog
  r = h.send(moog::Command::kNewPosition, 0.05f);
  if (!r) r = h.send(moog::Command::kNewPosition, 0.05f);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, moog::State::kFault2);
  EXPECT_EQ(moog::fault_names(r->faults), "WATCHDOG");
  e.stop();
  std::ifstream in(dir + "/frames.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(",130,"), std::string::npos) << "the record has the positions";
  EXPECT_NE(e.output().find("final state FAULT2, faults WATCHDOG"), std::string::npos)
      << e.output();
}

TEST(BaseEmulator, AnInjectedFaultLatchesAndAnUnknownOneIsRefused) {
  const std::string dir = temp_path("base_emulator_fault");
  run_command("mkdir -p " + dir);
  service::Child e = emulator(6110, dir, {"--fault", "ESTOP@1.5", "--watchdog-s", "0.5"});
  ASSERT_TRUE(e.wait_for("listening", std::chrono::seconds(10))) << e.output();
  Host h(6110);
  ASSERT_TRUE(h.until(moog::Command::kStart, moog::State::kEngaged, 3));
  ASSERT_TRUE(h.until(moog::Command::kNewPosition, moog::State::kFault2, 3));
  auto r = h.send(moog::Command::kNewPosition);
  if (!r) r = h.send(moog::Command::kNewPosition);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(moog::fault_names(r->faults), "ESTOP");
  const auto bad = run_command(bin("motioncue-base-emulator") + " --fault NOPE@1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("no fault named 'NOPE'"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace motioncue::test
