// The browser station against the running suite, over HTTP on loopback: the token on every
// request (a bus spy sees nothing without it), the state and the parameters, a command that
// engages the base and names its sender, the stream decimated and carrying the achieved cues, a
// client that never reads its stream stalling neither the station nor the chain, a thousand idle
// connections delaying no command, an emergency stop that does not wait behind another browser's
// command, a set stored by name and loaded back, and the station under DDS Security.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <sys/resource.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "config_files.hpp"
#include "console_calls.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/math/frames.hpp"
#include "motioncue/washout/param_schema.hpp"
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

// The station's threads, from its /proc status.
long threads_of(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Threads:", 0) == 0) return std::stol(line.substr(8));
  return -1;
}

// A stream read on a thread of its own: its events, parsed, as they come.
class StreamReader {
 public:
  StreamReader(int port, const std::string& token)
      : thread_([this, port, token] {
          httplib::Client c("127.0.0.1", port);
          c.set_read_timeout(30, 0);
          std::string buffer;
          c.Get("/api/stream", {{"Authorization", "Bearer " + token}},
                [&](const char* data, std::size_t n) {
                  buffer.append(data, n);
                  for (auto end = buffer.find("\n\n"); end != std::string::npos;
                       end = buffer.find("\n\n")) {
                    const std::string line = buffer.substr(0, end);
                    buffer.erase(0, end + 2);
                    if (line.rfind("data: ", 0) != 0) continue;
                    std::lock_guard<std::mutex> lk(m_);
                    events_.push_back(nlohmann::json::parse(line.substr(6)));
                  }
                  return !stop_;
                });
        }) {}
  ~StreamReader() {
    stop_ = true;
    thread_.join();
  }
  std::vector<nlohmann::json> events() {
    std::lock_guard<std::mutex> lk(m_);
    return events_;
  }
  std::size_t fresh() {
    std::lock_guard<std::mutex> lk(m_);
    return static_cast<std::size_t>(std::count_if(
        events_.begin(), events_.end(), [](const auto& e) { return e.value("fresh", false); }));
  }
  // Waits until `n` more fresh events than now have come, for up to `timeout`.
  bool wait_fresh(std::size_t n, std::chrono::seconds timeout) {
    const std::size_t from = fresh();
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (fresh() < from + n) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

 private:
  std::mutex m_;
  std::vector<nlohmann::json> events_;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: it uses the members above
};

// The monitor streams carry the achieved cues: flying a pushover and pull-up with the base
// engaged, the specific force at the pilot's head from the measured lengths is gravity plus the
// motion, it follows the commanded one (heave: the error's 90th percentile under 0.4 of the
// motion's rms; measured 0.006 against 0.079 m/s^2), and the achieved pose follows the commanded
// pose (2.5 mm). (These plots showed the base's tracking limit-cycling mid-stroke, 3 Hz and
// several m/s^2, on the turbulent approach and the periodic flight: fixed in the base's
// reference, kTrackingBandwidth. The turbulent approach's gusts are beyond the base's own
// response, so its heave error is a measure of the base, not of these streams.)
TEST(Station, TheStreamCarriesTheCuesTheBaseAchieves) {
  Suite s(90, "station_cues");
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28087"});
  const std::string token = token_of(st.output());
  ASSERT_TRUE(status_shows(90, "MOTION ENGAGED")) << s.dir();
  StreamReader stream(28087, token);
  // Flown from an engaged base (engaging while the chain already flies is another case).
  s.start("flight",
          {"--scenario", std::string(MOTIONCUE_CONFIG_DIR) + "/scenarios/pushover-pullup.yaml",
           "--wait-subscribers", "1"});
  ASSERT_TRUE(stream.wait_fresh(300, std::chrono::seconds(60))) << "no monitor samples";
  // The commanded heave cue by its sample time, and the achieved one by the sample time of the
  // command the base followed: compared at the same times (the two streams' means are of
  // windows 33 ms apart at most).
  std::map<double, double> commanded;
  std::map<double, double> achieved;
  double worst_position = 0;
  for (const nlohmann::json& e : stream.events()) {
    if (e["simulator"].is_null() || e["platform"].is_null()) continue;
    commanded[e["t"].get<double>()] = e["simulator"]["f"][2].get<double>();
    if (e["platform"]["mode"] != "ENGAGED" || e["platform"]["t"].get<double>() < 1.0) continue;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(e["achieved"]["f"][i].get<double>())) << e.dump();
      ASSERT_TRUE(std::isfinite(e["achieved"]["w"][i].get<double>())) << e.dump();
      worst_position =
          std::max(worst_position, std::abs(e["platform"]["position"][i].get<double>() -
                                            e["simulator"]["position"][i].get<double>()));
    }
    achieved[e["platform"]["t"].get<double>()] = e["achieved"]["f"][2].get<double>();
  }
  std::vector<double> achieved_z, commanded_z;
  std::string worst;  // the pairs furthest apart, for the failure message
  double worst_gap = 0;
  for (const auto& [t, a] : achieved) {
    const auto after = commanded.lower_bound(t);
    if (after == commanded.begin() || after == commanded.end()) continue;
    const auto before = std::prev(after);
    const double u = (t - before->first) / (after->first - before->first);
    achieved_z.push_back(a);
    commanded_z.push_back(before->second + u * (after->second - before->second));
    if (std::abs(a - commanded_z.back()) > worst_gap) {
      worst_gap = std::abs(a - commanded_z.back());
      worst = "at t " + std::to_string(t) + " s: achieved " + std::to_string(a) + ", commanded " +
              std::to_string(commanded_z.back()) + " (from " + std::to_string(before->first) +
              " and " + std::to_string(after->first) + " s)";
    }
  }
  ASSERT_GT(achieved_z.size(), 100u);
  const double n = static_cast<double>(achieved_z.size());
  double mean_a = 0, mean_c = 0, motion = 0;
  std::vector<double> error;
  for (std::size_t k = 0; k < achieved_z.size(); ++k) mean_a += achieved_z[k] / n;
  for (std::size_t k = 0; k < achieved_z.size(); ++k) mean_c += commanded_z[k] / n;
  for (std::size_t k = 0; k < achieved_z.size(); ++k) {
    motion += (commanded_z[k] - mean_c) * (commanded_z[k] - mean_c) / n;
    error.push_back(std::abs(achieved_z[k] - commanded_z[k]));
  }
  // The 90th percentile of the error: a few samples of a base that took a late command now and
  // then (its reference corrected by a fraction of a millimetre: 0.2 m/s^2 for a tick) are real
  // but rare.
  std::sort(error.begin(), error.end());
  const double p90 = error[error.size() * 9 / 10];
  RecordProperty("heave_cue_rms_motion", std::to_string(std::sqrt(motion)));
  RecordProperty("heave_cue_p90_error", std::to_string(p90));
  EXPECT_NEAR(mean_a, -kGravity, 0.3) << "the achieved f_z is not gravity plus the motion";
  EXPECT_NEAR(mean_a, mean_c, 0.1);
  EXPECT_GT(std::sqrt(motion), 0.05) << "m/s^2: the commanded heave cue hardly moved";
  EXPECT_LT(p90, 0.4 * std::sqrt(motion))
      << "the achieved heave cue does not follow the commanded one; the worst " << worst;
  EXPECT_LT(worst_position, 0.01) << "m: the achieved pose did not follow the commanded one";
}

// A thousand idle connections (each the station keeps for its keep-alive time, 2 s) delay no
// command, stop no stream (the readers' callbacks keep coming), and cost a bounded memory; the
// threads they took end afterwards. Before the station gave each connection a thread of its own,
// sixteen threads served them in turn: a request behind them waited two minutes.
TEST(Station, AThousandIdleConnectionsDelayNoCommandAndStopNoStream) {
  rlimit r{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &r), 0);
  r.rlim_cur = std::max<rlim_t>(r.rlim_cur, std::min<rlim_t>(r.rlim_max, 4096));
  ::setrlimit(RLIMIT_NOFILE, &r);
  ASSERT_GE(r.rlim_cur, 1100u) << "this test needs 1100 open files";
  Suite s(85, "station_idle");
  Child& platform = s.start_ready("platform", {});
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28083"});
  const std::string token = token_of(st.output());
  StreamReader stream(28083, token);
  ASSERT_TRUE(stream.wait_fresh(10, std::chrono::seconds(30))) << "no monitor samples";
  const long rss_before = rss_kb(st.pid());

  struct Fds {
    std::vector<int> fds;
    ~Fds() {
      for (const int fd : fds) ::close(fd);
    }
  } idle;
  for (int k = 0; k < 1000; ++k) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(28083);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "connection " << k;
    idle.fds.push_back(fd);
  }
  httplib::Client c("127.0.0.1", 28083);
  c.set_connection_timeout(20, 0);
  c.set_read_timeout(20, 0);
  const auto stop = c.Post("/api/motion", {{"Authorization", "Bearer " + token}},
                           R"({"command": "emergency_stop"})", "application/json");
  ASSERT_TRUE(stop) << "no answer beside a thousand idle connections";
  EXPECT_EQ(stop->status, 200) << stop->body;
  EXPECT_TRUE(status_shows(85, "EMERGENCY STOP", std::chrono::seconds(20))) << platform.output();
  EXPECT_TRUE(stream.wait_fresh(10, std::chrono::seconds(20))) << "the stream stopped";
  EXPECT_LT(rss_kb(st.pid()) - rss_before, 64000) << "kB for a thousand idle connections";
  EXPECT_LE(threads_of(st.pid()), 1100);

  for (const int fd : idle.fds) ::close(fd);
  idle.fds.clear();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (threads_of(st.pid()) > 100 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_LE(threads_of(st.pid()), 100) << "the idle connections' threads did not end";
}

// A flight model that is seen but never answers: its state (FlightPhase) is written, its command
// reader counts what it gets.
class MuteFlightModel {
 public:
  explicit MuteFlightModel(int domain)
      : part_(test_participant(domain, "mute-flight")),
        phase_(part_, bus::topic::kFlightPhase, "state"),
        in_(part_, bus::topic::kFlightCommand, "command",
            [this](const msg::FlightCommand&) { ++commands_; }),
        writer_([this] {
          msg::FlightPhase p;
          p.scenario("mute");
          while (!stop_) {
            p.header().seq(p.header().seq() + 1);  // a live writer's counter moves on
            phase_.write(p);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
          }
        }) {}
  ~MuteFlightModel() {
    stop_ = true;
    writer_.join();
    in_.stop();
  }
  int commands() const { return commands_.load(); }

 private:
  bus::Participant part_;
  bus::Writer<msg::FlightPhase, msg::FlightPhasePubSubType> phase_;
  std::atomic<int> commands_{0};
  std::atomic<bool> stop_{false};
  bus::Reader<msg::FlightCommand, msg::FlightCommandPubSubType> in_;
  std::thread writer_;
};

// One browser's command waits for an answer that never comes (5 s); another browser's emergency
// stop, sent meanwhile, is answered while the first still waits.
TEST(Station, AnEmergencyStopDoesNotWaitBehindAnotherBrowsersCommand) {
  Suite s(86, "station_lanes");
  MuteFlightModel mute(86);
  Child& platform = s.start_ready("platform", {});
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28084"});
  const std::string token = token_of(st.output());
  const httplib::Headers bearer{{"Authorization", "Bearer " + token}};
  ASSERT_TRUE(status_shows(86, "MOTION PARKED"));

  std::atomic<bool> freeze_done{false};
  int freeze_status = 0;
  std::thread first([&] {
    httplib::Client c("127.0.0.1", 28084);
    c.set_read_timeout(30, 0);
    const auto r = c.Post("/api/flight", bearer, R"({"command": "freeze"})", "application/json");
    freeze_status = r ? r->status : -1;
    freeze_done = true;
  });
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (mute.commands() == 0 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const bool reached = mute.commands() > 0;
  httplib::Client c("127.0.0.1", 28084);
  c.set_read_timeout(30, 0);
  const auto stop =
      c.Post("/api/motion", bearer, R"({"command": "emergency_stop"})", "application/json");
  const bool first_still_waiting = !freeze_done.load();
  first.join();
  ASSERT_TRUE(reached) << "the freeze never reached the flight model: " << freeze_status;
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 200) << stop->body;
  EXPECT_TRUE(first_still_waiting) << "the emergency stop waited for the freeze's answer";
  EXPECT_EQ(freeze_status, 504) << "the mute flight model's freeze is not confirmed";
  EXPECT_TRUE(status_shows(86, "EMERGENCY STOP", std::chrono::seconds(20))) << platform.output();
}

// The page stores the supervisor's target set by name, in the station's own directory: never
// over a shipped set, over one stored before only when asked; the stored file holds the value
// set through the station and who stored it; the set loads back by name.
TEST(Station, StoresTheTargetSetByNameAndLoadsItBack) {
  Suite s(87, "station_store");
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  const std::string store = s.dir() + "/sets";
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28085", "--store-dir", store});
  const std::string token = token_of(st.output());
  const httplib::Headers bearer{{"Authorization", "Bearer " + token}};
  httplib::Client c("127.0.0.1", 28085);
  c.set_read_timeout(30, 0);
  const auto post = [&](const std::string& body) {
    const auto r = c.Post("/api/params", bearer, body, "application/json");
    return r ? std::make_pair(r->status, r->body) : std::make_pair(-1, std::string());
  };
  EXPECT_EQ(post(R"({"set": {"sway_roll.W3": 60}})").first, 200);
  const auto stored = post(R"({"store": "pilot-x"})");
  EXPECT_EQ(stored.first, 200) << stored.second;
  const config::ParamSetFile f = config::load_param_set(store + "/pilot-x.yaml");
  EXPECT_EQ(f.configuration, "AW4G");
  EXPECT_DOUBLE_EQ(
      washout::ParamSchema::instance()
          .find("sway_roll.W3")
          ->to_file(washout::ParamSchema::instance().find("sway_roll.W3")->get(f.params)),
      60);
  std::ifstream in(store + "/pilot-x.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("stored by bearer client from 127.0.0.1"), std::string::npos) << text;
  EXPECT_NE(text.find("sway_roll.W3 50 -> 60"), std::string::npos) << "the change since, noted";

  const auto again = post(R"({"store": "pilot-x"})");
  EXPECT_EQ(again.first, 409);
  EXPECT_NE(again.second.find("stored already"), std::string::npos) << again.second;
  EXPECT_EQ(post(R"({"store": "pilot-x", "replace": true})").first, 200);
  const auto shipped = post(R"({"store": "CW"})");
  EXPECT_EQ(shipped.first, 409);
  EXPECT_NE(shipped.second.find("shipped"), std::string::npos) << shipped.second;
  EXPECT_FALSE(std::filesystem::exists(store + "/CW.yaml"));

  const auto sets = c.Get("/api/sets", bearer);
  ASSERT_TRUE(sets);
  const nlohmann::json j = nlohmann::json::parse(sets->body);
  EXPECT_EQ(j["stored"], nlohmann::json::array({"pilot-x"}));
  EXPECT_NE(std::find(j["shipped"].begin(), j["shipped"].end(), "CW"), j["shipped"].end());
  // The target W3 as the station shows it, once it is `want` (up to 10 s).
  const auto target_becomes = [&](double want) {
    double now = -1;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    do {
      const auto r = c.Get("/api/params", bearer);
      if (r && r->status == 200)
        for (const auto& p : nlohmann::json::parse(r->body))
          if (p["name"] == "sway_roll.W3" && p.contains("target")) now = p["target"].get<double>();
      if (now == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } while (std::chrono::steady_clock::now() < until);
    ADD_FAILURE() << "sway_roll.W3's target is " << now << ", not " << want;
    return false;
  };
  const config::ParamSetFile cw = config::load_param_set(washout_config("CW"));
  const double cw_w3 =
      washout::ParamSchema::instance()
          .find("sway_roll.W3")
          ->to_file(washout::ParamSchema::instance().find("sway_roll.W3")->get(cw.params));
  ASSERT_NE(cw_w3, 60) << "the test needs CW's W3 to differ from the stored one";
  EXPECT_EQ(post(R"({"load": "CW"})").first, 200);
  EXPECT_TRUE(target_becomes(cw_w3));
  const auto back = post(R"({"load": "pilot-x"})");
  EXPECT_EQ(back.first, 200) << back.second;
  EXPECT_TRUE(target_becomes(60)) << "the stored set did not load back";
}

// Under DDS Security the station has an identity of its own (the role station, permitted what the
// instructor is): the platform obeys its engage and names the browser session, authenticated as
// the station.
TEST(Station, UnderDdsSecurityItCommandsWithItsOwnIdentity) {
  Suite s(89, "station_secure");
  const CommandResult pki = run_command(std::string(MOTIONCUE_SOURCE_DIR) +
                                        "/deploy/security/make-pki.sh " + s.dir() + "/pki");
  ASSERT_EQ(pki.exit_code, 0) << pki.output;
  s.security(s.dir() + "/pki");
  Child& platform = s.start_ready("platform", {});
  Child& st = s.start_ready("station", {"--listen", "127.0.0.1:28086"});
  const std::string token = token_of(st.output());
  const httplib::Headers bearer{{"Authorization", "Bearer " + token}};
  httplib::Client c("127.0.0.1", 28086);
  c.set_read_timeout(30, 0);
  const auto engage = c.Post("/api/motion", bearer, R"({"command": "engage"})", "application/json");
  ASSERT_TRUE(engage);
  EXPECT_EQ(engage->status, 200) << engage->body << "\n" << st.output();
  EXPECT_TRUE(platform.wait_for("from station (says motioncue-station bearer client",
                                std::chrono::seconds(5)))
      << platform.output();
  const auto park = c.Post("/api/motion", bearer, R"({"command": "park"})", "application/json");
  ASSERT_TRUE(park);
  EXPECT_EQ(park->status, 200) << park->body;
}

}  // namespace
}  // namespace motioncue::test
