// motioncue-station: the instructor station in a browser (issue 26). A DDS participant with the
// instructor's role (service::InstructorLink, as the console) and a web server (cpp-httplib):
// one page and a JSON API, every request through station::Api (the token, the origin, strict
// bodies, bounded rates; DDS-free and unit-tested). Its web threads stay at normal priority and
// never touch a DDS callback: the readers' callbacks only store the newest sample under a lock,
// and the HTTP threads read it.
//
// At start it prints `motioncue-station: open http://ADDR:PORT/?token=TOKEN`. Listening on an
// address other than loopback needs TLS (--tls-cert, --tls-key).
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/driver_yaml.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/platform/workspace.hpp"
#include "motioncue/service/instructor_link.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/station/api.hpp"
#include "motioncue/washout/param_schema.hpp"

// Last: it defines macros that Eigen's headers (through the geometry) must not see.
#include <httplib.h>  // NOLINT(llvm-include-order)

using namespace motioncue;
using nlohmann::json;

namespace {

constexpr const char* kName = "motioncue-station";
constexpr int kMaxStreams = 4;  // browsers streaming at once

std::string random_hex(std::size_t bytes) {
  std::random_device rd;  // the system's random source (getrandom)
  std::string out;
  static const char* hex = "0123456789abcdef";
  for (std::size_t i = 0; i < bytes; ++i) {
    const unsigned b = rd() & 0xff;
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json array_of(const double* v, std::size_t n) {
  json a = json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

double age_s(service::Clock::time_point at) {  // s since the source last spoke
  return std::chrono::duration<double>(service::Clock::now() - at).count();
}

station::Answer answer_of(int rc, const std::string& reason) {
  if (rc == 0) return {station::Outcome::kAccepted, ""};
  if (rc == 1) return {station::Outcome::kRefused, reason};
  return {station::Outcome::kTimeout, reason};
}

// The API's bus over the instructor link.
class LinkBus final : public station::Bus {
 public:
  explicit LinkBus(service::InstructorLink& link) : link_(link) {}

  json state() override {
    link_.poll();
    const service::InstructorView v = link_.view();
    json s;
    const auto& p = v.platform;
    s["platform"] = v.have_platform && !v.platform_gone
                        ? json{{"mode", platform::mode_name(static_cast<platform::Mode>(p.mode()))},
                               {"fault", service::text_of(p.fault())},
                               {"emergency_stop", p.emergency_stop()},
                               {"local_stop", p.local_stop()},
                               {"age_s", age_s(v.platform_at)}}
                        : json();
    s["washout"] = v.have_status ? json{{"set", v.status.set_name()},
                                        {"rate_limiting", v.status.rate_limiting()},
                                        {"limited", v.status.limited()},
                                        {"rejected", v.status.rejected_reason()},
                                        {"age_s", age_s(v.status_at)}}
                                 : json();
    s["supervisor"] = v.have_supervisor ? json{{"set", v.supervisor.active_set()},
                                               {"pilot", v.supervisor.pilot()},
                                               {"phase", v.supervisor.schedule_phase()},
                                               {"modified", v.supervisor.modified()},
                                               {"age_s", age_s(v.supervisor_at)}}
                                        : json();
    s["flight"] =
        v.have_phase
            ? json{{"scenario", v.phase.scenario()},           {"frozen", v.phase.frozen()},
                   {"on_ground", v.phase.on_ground()},         {"touchdown", v.phase.touchdown()},
                   {"turbulence", v.phase.turbulence_level()}, {"age_s", age_s(v.phase_at)}}
            : json();
    s["unseen"] = v.unseen;
    s["writer_alarm"] = v.writer_alarm;
    return s;
  }

  json params() override {
    link_.poll();
    const service::InstructorView v = link_.view();
    json out = json::array();
    for (const washout::ParamSpec& s : washout::ParamSchema::instance().specs()) {
      json p{{"name", s.name},     {"group", s.group},
             {"unit", s.unit},     {"min", s.min},
             {"max", s.max},       {"rate_limit", s.rate_limit},
             {"symbol", s.symbol}, {"description", s.description}};
      for (const auto& t : v.targets.params())
        if (t.name() == s.name) p["target"] = s.to_file(t.value());
      for (const auto& e : v.status.effective())
        if (e.name() == s.name) p["effective"] = s.to_file(e.value());
      out.push_back(p);
    }
    return out;
  }

  json history() override {
    link_.poll();
    json out = json::array();
    for (const auto& c : link_.view().supervisor.history())
      out.push_back({{"wall_time_ns", c.wall_time_ns()},
                     {"who", c.who()},
                     {"source", c.source()},
                     {"what", c.what()}});
    return out;
  }

  station::Answer motion(const std::string& command, const std::string& source) override {
    const msg::MotionCommandKind k = command == "engage" ? msg::MotionCommandKind::ENGAGE
                                     : command == "park" ? msg::MotionCommandKind::PARK
                                     : command == "emergency_stop"
                                         ? msg::MotionCommandKind::EMERGENCY_STOP
                                         : msg::MotionCommandKind::RESET_FAULT;
    std::string reason;
    const int rc = link_.motion(k, &reason, source);
    return answer_of(rc, reason);
  }

  station::Answer flight(const std::string& command, const std::string& scenario,
                         const std::string& source) override {
    const msg::FlightCommandKind k = command == "freeze"   ? msg::FlightCommandKind::FREEZE
                                     : command == "resume" ? msg::FlightCommandKind::RESUME
                                                           : msg::FlightCommandKind::SCENARIO;
    std::string reason;
    const int rc = link_.flight(k, scenario, &reason, source);
    return answer_of(rc, reason);
  }

  station::Answer params(const station::ParamChange& c, const std::string& source) override {
    msg::ParamRequest r;
    std::string reason;
    switch (c.kind) {
      case station::ParamChange::Kind::kSet:
        for (const auto& [name, value] : c.values) {  // one at a time, each confirmed
          msg::SetOne one;
          one.name(name);
          one.value(washout::ParamSchema::instance().find(name)->from_file(value));  // SI
          r.change().set_one(one);
          const int rc = link_.request(r, &reason, source);
          if (rc != 0) return answer_of(rc, name + ": " + reason);
        }
        return {station::Outcome::kAccepted, ""};
      case station::ParamChange::Kind::kPilot: {
        msg::SelectPilot pilot;
        pilot.pilot(c.name);
        r.change().select_pilot(pilot);
        return answer_of(link_.request(r, &reason, source), reason);
      }
      case station::ParamChange::Kind::kLoad:
        return load(c.name, source);
      case station::ParamChange::Kind::kStore:
        break;
    }
    return {station::Outcome::kRefused,
            "storing a set is the console's (motioncue-console store FILE) for now"};
  }

 private:
  // A set by name (configs/washout/NAME.yaml on this computer) or by path.
  station::Answer load(const std::string& name, const std::string& source) {
    const bool plain = name.find('/') == std::string::npos && name.find('.') == std::string::npos;
    const std::string path = plain ? service::config_dir() + "/washout/" + name + ".yaml" : name;
    config::ParamSetFile f;
    try {
      f = config::load_param_set(path);
    } catch (const std::exception& e) {
      return {station::Outcome::kRefused, e.what()};
    }
    msg::SetAll all;
    all.set_name(f.configuration);
    all.cost_order(service::wire_cost_order(f.params.cost_order));
    service::fill_params(all.params(), f.params);
    msg::ParamRequest r;
    r.change().set_all(std::move(all));
    std::string reason;
    return answer_of(link_.request(r, &reason, source), reason);
  }

  service::InstructorLink& link_;
};

// The newest cue samples, for the stream: the readers' callbacks store them, the HTTP threads
// read them (each under the lock for a copy only).
class CueTap {
 public:
  explicit CueTap(bus::Participant& part)
      : aircraft_(part, bus::topic::kAircraftMotion, "stream_latest_be",
                  [this](const msg::AircraftMotion& m) {
                    std::lock_guard<std::mutex> lk(m_);
                    aircraft_s_ = m;
                    ++seq_;
                  }),
        pose_(part, bus::topic::kPlatformPose, "stream_latest_be",
              [this](const msg::PlatformPose& m) {
                std::lock_guard<std::mutex> lk(m_);
                pose_s_ = m;
              }),
        state_(part, bus::topic::kPlatformState, "stream_latest_be",
               [this](const msg::PlatformState& m) {
                 std::lock_guard<std::mutex> lk(m_);
                 state_s_ = m;
               }) {}
  ~CueTap() {
    aircraft_.stop();
    pose_.stop();
    state_.stop();
  }
  // One stream event's data, and its sequence (the aircraft's samples seen).
  json sample(unsigned long long* seq) {
    std::lock_guard<std::mutex> lk(m_);
    *seq = seq_;
    return {{"t", aircraft_s_.header().sample_time_s()},
            {"aircraft",
             {{"f", array_of(aircraft_s_.specific_force().data(), 3)},
              {"w", array_of(aircraft_s_.body_rate().data(), 3)}}},
            {"simulator",
             {{"f", array_of(pose_s_.pilot_force().data(), 3)},
              {"w", array_of(pose_s_.body_rate().data(), 3)},
              {"position", array_of(pose_s_.position().data(), 3)},
              {"attitude", array_of(pose_s_.attitude().data(), 3)}}},
            {"platform",
             {{"measured", array_of(state_s_.measured().data(), 6)},
              {"position", array_of(state_s_.position().data(), 3)},
              {"attitude", array_of(state_s_.attitude().data(), 3)}}}};
  }

 private:
  std::mutex m_;
  msg::AircraftMotion aircraft_s_;
  msg::PlatformPose pose_s_;
  msg::PlatformState state_s_;
  unsigned long long seq_ = 0;
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> aircraft_;
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> pose_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_;
};

// A request as station::Api takes it.
station::Request request_of(const httplib::Request& q) {
  station::Request r;
  r.method = q.method;
  r.path = q.path;
  r.body = q.body;
  r.remote = q.remote_addr;
  for (const auto& [k, v] : q.headers) {
    std::string lower = k;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    r.headers[lower] = v;
  }
  for (const auto& [k, v] : q.params) r.query[k] = v;
  return r;
}

double now_s() {
  return static_cast<double>(runtime::monotonic_ns()) * 1e-9;
}

struct Options {
  std::string listen, host, token, cert, key, web;
  int port = 0;
  platform::Geometry geometry;
};

Options options_of(const cli::Args& args) {
  Options o;
  o.listen = args.get("--listen");
  const auto colon = o.listen.rfind(':');
  if (!config::is_ipv4_endpoint(o.listen)) args.fail("--listen", "must be ADDR:PORT (IPv4)");
  o.host = o.listen.substr(0, colon);
  o.port = std::stoi(o.listen.substr(colon + 1));
  const bool loopback = o.host.rfind("127.", 0) == 0;
  if (args.has("--tls-cert") != args.has("--tls-key"))
    args.fail("--tls-cert", "needs --tls-key, and the other way round");
  if (!loopback && !args.has("--tls-cert"))
    args.fail("--listen",
              "an address other than loopback (" + o.host +
                  ") needs TLS: give --tls-cert and --tls-key (the token would cross the network "
                  "in the clear)");
  if (args.has("--tls-cert")) o.cert = args.get("--tls-cert"), o.key = args.get("--tls-key");
  o.token = args.has("--token-file") ? read_file(args.get("--token-file")) : random_hex(16);
  while (!o.token.empty() && (o.token.back() == '\n' || o.token.back() == '\r')) o.token.pop_back();
  if (!station::Api::valid_token(o.token))
    args.fail("--token-file", "the token must be at least 32 lower-case hex digits (128 bits)");
  o.web = args.get("--web");
  o.geometry = config::load_geometry(args.get("--geometry"));
  return o;
}

// The stroke and the single-axis reach, for the page's plots.
json limits_of(const platform::Geometry& g) {
  json reach = json::array();
  for (const platform::AxisReach& r : platform::workspace_reach(g))
    reach.push_back({-r.minus, r.plus});
  return {{"min_length", g.min_length}, {"max_length", g.max_length}, {"reach", reach}};
}

class StationNode {
 public:
  StationNode(const cli::Args& args, Options o)
      : o_(std::move(o)),
        link_(args, kName, kName),
        bus_(link_),
        api_(api_options(), bus_, [] { return random_hex(8); }),
        tap_(link_.participant()),
        limits_(limits_of(o_.geometry)) {
    if (o_.cert.empty())
      server_ = std::make_unique<httplib::Server>();
    else
      server_ = std::make_unique<httplib::SSLServer>(o_.cert.c_str(), o_.key.c_str());
    if (!server_->is_valid())
      throw std::runtime_error("TLS: cannot use " + o_.cert + " and " + o_.key);
    configure();
    if (!server_->bind_to_port(o_.host.c_str(), o_.port))  // before it says it is ready
      throw std::runtime_error("cannot listen on " + o_.listen + " (in use?)");
  }
  void run();

 private:
  station::ApiOptions api_options() const;
  void configure();
  void serve(const httplib::Request& q, httplib::Response& res);
  void stream(const httplib::Request& q, httplib::Response& res);

  Options o_;
  service::InstructorLink link_;
  LinkBus bus_;
  station::Api api_;
  CueTap tap_;
  json limits_;
  std::unique_ptr<httplib::Server> server_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> streams_{0};
};

station::ApiOptions StationNode::api_options() const {
  station::ApiOptions a;
  a.token = o_.token;
  const std::string scheme = o_.cert.empty() ? "http://" : "https://";
  a.origins = {scheme + o_.listen, scheme + "localhost:" + std::to_string(o_.port)};
  a.secure_cookie = !o_.cert.empty();
  a.files["/"] = {"text/html; charset=utf-8", read_file(o_.web + "/station.html")};
  a.files["/station.js"] = {"text/javascript", read_file(o_.web + "/station.js")};
  a.files["/station.css"] = {"text/css", read_file(o_.web + "/station.css")};
  a.files["/dygraph.min.js"] = {"text/javascript",
                                read_file("/usr/share/javascript/dygraphs/dygraph.min.js")};
  a.files["/dygraph.css"] = {"text/css", read_file("/usr/share/javascript/dygraphs/dygraph.css")};
  return a;
}

void StationNode::configure() {
  httplib::Server& s = *server_;
  // Bounded threads: 16, of which streams take at most kMaxStreams (the rest answer requests).
  s.new_task_queue = [] { return new httplib::ThreadPool(16); };
  s.set_payload_max_length(64 * 1024);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(2, 0);  // a client that does not read is dropped, not waited on
  s.set_keep_alive_max_count(100);
  s.set_keep_alive_timeout(2);  // an idle connection gives its thread back soon
  s.set_socket_options([](socket_t fd) {
    const int one = 1, send_buffer = 64 * 1024;  // a stream that is not read fills it in seconds
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &send_buffer, sizeof send_buffer);
  });
  const auto handler = [this](const httplib::Request& q, httplib::Response& res) { serve(q, res); };
  s.Get(".*", handler);
  s.Post(".*", handler);
}

void StationNode::serve(const httplib::Request& q, httplib::Response& res) {
  const station::Request r = request_of(q);
  if (r.path == "/api/stream" && r.method == "GET" && api_.authorized(r)) return stream(q, res);
  station::Response out = api_.handle(r, now_s());    // thread-safe: no request waits on another
  if (r.path == "/api/state" && out.status == 200) {  // the limits for the page's plots
    json s = json::parse(out.body);
    s["limits"] = limits_;
    out.body = s.dump();
  }
  res.status = out.status;
  for (const auto& [k, v] : out.headers) res.set_header(k, v);
  res.set_content(out.body, out.content_type);
}

// Server-sent events at most 30 a second; at most kMaxStreams streams; each ends when its client
// goes, or stops reading (a write that waits 2 s on a full socket buffer ends it: the thread is
// free).
void StationNode::stream(const httplib::Request&, httplib::Response& res) {
  if (streams_.load() >= kMaxStreams) {
    res.status = 503;
    res.set_content(R"({"error": "too many streams"})", "application/json");
    return;
  }
  ++streams_;
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, last = 0ull](std::size_t, httplib::DataSink& sink) mutable {
        std::this_thread::sleep_for(std::chrono::milliseconds(34));  // at most 30 a second
        if (stopping_) return false;
        unsigned long long seq = 0;
        json e = tap_.sample(&seq);
        e["fresh"] = seq != last;
        last = seq;
        const std::string line = "data: " + e.dump() + "\n\n";
        return sink.write(line.data(), line.size());
      },
      [this](bool) { --streams_; });
}

void StationNode::run() {
  std::thread web([this] {
    service::normal_priority();
    server_->listen_after_bind();
  });
  std::printf("%s: open %s://%s/?token=%s\n", kName, o_.cert.empty() ? "http" : "https",
              o_.listen.c_str(), o_.token.c_str());
  std::fflush(stdout);
  service::announce_ready(kName);
  while (!runtime::stop_requested()) runtime::sleep_until_ns(runtime::monotonic_ns() + 50'000'000);
  stopping_ = true;
  server_->stop();
  web.join();
}

int run(cli::Args& args) {
  StationNode node(args, options_of(args));
  node.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName,
      "The instructor station in a browser: live cue plots and every control, behind a token.",
      [](cli::Args& a) {
        a.option("--listen", "ADDR:PORT", "where the page is served", "127.0.0.1:8080")
            .option("--token-file", "FILE", "the token (32+ hex digits) instead of a random one")
            .option("--tls-cert", "FILE.pem", "serve HTTPS with this certificate")
            .option("--tls-key", "FILE.pem", "and this key")
            .option("--geometry", "FILE.yaml", "the motion base's geometry (the plots' limits)",
                    service::config_dir() + "/platform/default.yaml")
            .option("--web", "DIR", "the page's files", MOTIONCUE_WEB_DIR);
      },
      run, [](const cli::Args& a) { options_of(a); });
}
