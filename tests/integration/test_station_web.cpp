// The browser station against the running suite, over HTTP on loopback: the token on every
// request (a bus spy sees nothing without it), the state and the parameters, a command that
// engages the base and names its sender, the stream decimated, and a client that never reads
// its stream stalling neither the station nor the chain.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <mutex>
#include <thread>

#include "ControlPubSubTypes.h"
#include "config_files.hpp"
#include "console_calls.hpp"
#include "motioncue/dds/participant.hpp"
#include "suite_fixture.hpp"

// After the project's headers (it defines macros Eigen's must not see).
#include <httplib.h>  // NOLINT(llvm-include-order)

namespace motioncue::test {
namespace {

// Every motion command anyone writes on the domain, with its source.
class MotionSpy {
 public:
  explicit MotionSpy(int domain)
      : part_(test_participant(domain, "test-spy")),
        in_(part_, bus::topic::kMotionCommand, "command", [this](const msg::MotionCommand& c) {
          std::lock_guard<std::mutex> lk(m_);
          sources_.push_back(c.source());
        }) {}
  std::vector<std::string> sources() {
    std::lock_guard<std::mutex> lk(m_);
    return sources_;
  }

 private:
  bus::Participant part_;
  std::mutex m_;
  std::vector<std::string> sources_;
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> in_;
};

std::string token_of(const std::string& log) {
  const auto at = log.find("?token=");
  return at == std::string::npos ? "" : log.substr(at + 7, 32);
}

long rss_kb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// A stream asked for and never read, with a small receive buffer: the station's side fills.
int stalled_stream(int port, const std::string& token) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string ask =
      "GET /api/stream HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " + token + "\r\n\r\n";
  EXPECT_EQ(::send(fd, ask.data(), ask.size(), 0), static_cast<ssize_t>(ask.size()));
  return fd;
}

TEST(Station, TheTokenGuardsEveryRequestAndACommandEngagesTheBaseNamingItsSender) {
  Suite s(81, "station");
  MotionSpy spy(81);
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform", {});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.periodic_scenario(), "--wait-subscribers", "1", "--repeat"});
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28081"});
  const std::string token = token_of(st.output());
  ASSERT_EQ(token.size(), 32u) << st.output();

  httplib::Client c("127.0.0.1", 28081);
  c.set_read_timeout(20, 0);
  auto no = c.Get("/api/state");
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 401);
  no = c.Post("/api/motion", R"({"command": "engage"})", "application/json");
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 401);
  const httplib::Headers bearer{{"Authorization", "Bearer " + token}};
  const httplib::Headers wrong{{"Authorization", "Bearer " + std::string(32, '0')}};
  no = c.Post("/api/motion", wrong, R"({"command": "engage"})", "application/json");
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 401);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_TRUE(spy.sources().empty()) << "nothing on the bus without the token";

  // The state, once the services are seen; the schema with its values.
  std::string state;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  do {
    const auto r = c.Get("/api/state", bearer);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    state = r->body;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } while (state.find("\"mode\":\"PARKED\"") == std::string::npos &&
           std::chrono::steady_clock::now() < end);
  EXPECT_NE(state.find("\"mode\":\"PARKED\""), std::string::npos) << state;
  const auto params = c.Get("/api/params", bearer);
  ASSERT_TRUE(params);
  EXPECT_NE(params->body.find("\"name\":\"sway_roll.G1\""), std::string::npos);
  const auto bad =
      c.Post("/api/params", bearer, R"({"set": {"sway_roll.G1": 1e9}})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400) << bad->body;

  // Four clients (the most streams it serves) ask for the stream and never read it: a fifth is
  // refused, requests are still answered, and each of the four is dropped once its socket
  // buffer is full.
  struct Fds {
    std::vector<int> fds;
    ~Fds() {
      for (const int fd : fds) ::close(fd);
    }
  } stalled;
  const long rss_before = rss_kb(st.pid());
  for (int k = 0; k < 4; ++k) stalled.fds.push_back(stalled_stream(28081, token));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto fifth = c.Get("/api/stream", bearer);
  ASSERT_TRUE(fifth);
  EXPECT_EQ(fifth->status, 503) << "at most 4 streams";

  const auto engage = c.Post("/api/motion", bearer, R"({"command": "engage"})", "application/json");
  ASSERT_TRUE(engage);
  EXPECT_EQ(engage->status, 200) << engage->body;
  EXPECT_TRUE(status_shows(81, "MOTION ENGAGED")) << s.child("platform").output();
  const auto sources = spy.sources();
  ASSERT_FALSE(sources.empty());
  EXPECT_NE(sources.front().find("motioncue-station bearer client from 127.0.0.1"),
            std::string::npos)
      << sources.front();

  // The stream, once the unread ones were dropped (a stream is refused with 503 until then; the
  // station notices a dropped client at its next write): at most 30 events a second.
  const auto start = std::chrono::steady_clock::now();
  int status = 503, events = 0;
  double took = 0, dropped_after = 0;
  while (status == 503 && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    events = 0;
    const auto t0 = std::chrono::steady_clock::now();
    dropped_after = std::chrono::duration<double>(t0 - start).count();
    httplib::Client sc("127.0.0.1", 28081);
    sc.set_read_timeout(3, 0);
    sc.Get(
        "/api/stream", bearer,
        [&](const httplib::Response& head) {
          status = head.status;
          return status != 503;
        },
        [&](const char* data, std::size_t n) {
          for (std::size_t i = 0; i + 5 < n; ++i) events += std::string(data + i, 6) == "data: ";
          return std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2);
        });
    took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status == 503) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  ASSERT_EQ(status, 200) << "the streams nobody read were never dropped";
  RecordProperty("unread_streams_dropped_after_s", std::to_string(dropped_after));
  EXPECT_GT(events, 10) << "events in " << took << " s";
  EXPECT_LE(events, 30 * took + 2) << "decimated to at most 30 a second";

  // The unread clients cost nothing: the station answers, its memory stays put, the base flies.
  const auto still = c.Get("/api/state", bearer);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->status, 200);
  EXPECT_LT(rss_kb(st.pid()) - rss_before, 20000) << "kB grown with clients that never read";
  EXPECT_TRUE(status_shows(81, "MOTION ENGAGED", std::chrono::seconds(10)));
}

}  // namespace
}  // namespace motioncue::test
