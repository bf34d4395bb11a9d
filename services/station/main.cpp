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
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "MonitorPubSubTypes.h"
#include "motioncue/config/driver_yaml.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/platform/workspace.hpp"
#include "motioncue/service/instructor_link.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/service/stored_set.hpp"
#include "motioncue/station/api.hpp"
#include "motioncue/washout/param_schema.hpp"

// Last: it defines macros that Eigen's headers (through the geometry) must not see.
#include <httplib.h>  // NOLINT(llvm-include-order)

using namespace motioncue;
using nlohmann::json;

namespace {

constexpr const char* kName = "motioncue-station";
constexpr int kMaxStreams = 4;                 // browsers streaming at once
constexpr std::size_t kMaxConnections = 1024;  // connections served at once, a thread each

// The web server's threads: a connection each, up to kMaxConnections at once, so that idle
// connections (each holds its thread for the keep-alive time, 2 s, then is closed) delay no
// other client; beyond that they wait their turn. A thread idle for 10 s ends. The threads
// inherit the web thread's normal priority.
class ConnectionPool final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override {
    std::lock_guard<std::mutex> lk(m_);
    jobs_.push_back(std::move(fn));
    if (jobs_.size() > idle_ && threads_ < kMaxConnections) {
      ++threads_;
      std::thread([this] { work(); }).detach();
    } else {
      wake_.notify_one();
    }
  }
  void shutdown() override {
    std::unique_lock<std::mutex> lk(m_);
    stop_ = true;
    wake_.notify_all();
    gone_.wait(lk, [this] { return threads_ == 0; });
  }
  std::size_t threads() {
    std::lock_guard<std::mutex> lk(m_);
    return threads_;
  }

 private:
  void work() {
    std::unique_lock<std::mutex> lk(m_);
    for (;;) {
      ++idle_;
      const bool job =
          wake_.wait_for(lk, std::chrono::seconds(10), [this] { return !jobs_.empty() || stop_; });
      --idle_;
      if (!job || jobs_.empty()) break;  // idle too long, or stopping with nothing to do
      std::function<void()> fn = std::move(jobs_.front());
      jobs_.pop_front();
      lk.unlock();
      fn();
      lk.lock();
    }
    --threads_;
    gone_.notify_all();  // under the lock: the pool outlives this
  }

  std::mutex m_;
  std::condition_variable wake_, gone_;
  std::deque<std::function<void()>> jobs_;
  std::size_t threads_ = 0, idle_ = 0;
  bool stop_ = false;
};

// cpp-httplib 0.11 listens with a backlog of 5: a burst of connections beyond it is refused
// before the server accepts any. Listening again on the same socket only sets a longer one
// (Linux), so the listening socket bound to `port` gets the system's longest (SOMAXCONN).
void lengthen_backlog(int port) {
  for (int fd = 0; fd < 1024; ++fd) {
    int listening = 0;
    socklen_t n = sizeof listening;
    sockaddr_in a{};
    socklen_t an = sizeof a;
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &n) == 0 && listening &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &an) == 0 && a.sin_family == AF_INET &&
        ntohs(a.sin_port) == port)
      ::listen(fd, SOMAXCONN);
  }
}

// As many open files as the hard limit allows (a thousand connections need as many).
void raise_open_files() {
  rlimit r{};
  if (::getrlimit(RLIMIT_NOFILE, &r) == 0 && r.rlim_cur < r.rlim_max) {
    r.rlim_cur = r.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &r);
  }
}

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
  LinkBus(service::InstructorLink& link, std::string store_dir)
      : link_(link), store_dir_(std::move(store_dir)) {}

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

  json sets() override {
    return {{"shipped", names_in(shipped_dir())}, {"stored", names_in(store_dir_)}};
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
    return store(c.name, c.replace, source);
  }

 private:
  static std::string shipped_dir() { return service::config_dir() + "/washout"; }

  // The sets in a directory: its NAME.yaml files whose NAME the station takes, sorted.
  static json names_in(const std::string& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      const std::filesystem::path p = e.path();
      if (p.extension() == ".yaml" && station::set_name(p.stem().string()))
        names.push_back(p.stem().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  // The supervisor's target set, to STORE_DIR/NAME.yaml: never over a shipped set's name, over a
  // stored one only with `replace`.
  station::Answer store(const std::string& name, bool replace, const std::string& source) {
    if (std::filesystem::exists(shipped_dir() + "/" + name + ".yaml"))
      return {station::Outcome::kRefused,
              "'" + name + "' is a shipped set: store under another name"};
    const std::string path = store_dir_ + "/" + name + ".yaml";
    if (std::filesystem::exists(path) && !replace)
      return {station::Outcome::kRefused,
              "a set named '" + name + "' is stored already: store it with replace to replace it"};
    if (!link_.wait(
            [](const service::InstructorView& v) { return v.have_targets && v.have_supervisor; },
            std::chrono::seconds(5)))
      return {station::Outcome::kTimeout, "no supervisor: nothing to store"};
    try {
      std::filesystem::create_directories(store_dir_);
      config::store_param_set(
          path, service::set_to_store(link_.view(), source + " (" + service::whoami() + ")",
                                      service::wall_now_ns()));
    } catch (const std::exception& e) {
      return {station::Outcome::kRefused, e.what()};
    }
    std::printf("%s: stored set %s to %s for %s\n", kName, name.c_str(), path.c_str(),
                source.c_str());
    std::fflush(stdout);
    return {station::Outcome::kAccepted, ""};
  }

  // A set by name: one this station stored, else a shipped one (configs/washout/NAME.yaml).
  station::Answer load(const std::string& name, const std::string& source) {
    const std::string stored = store_dir_ + "/" + name + ".yaml";
    const std::string path =
        std::filesystem::exists(stored) ? stored : shipped_dir() + "/" + name + ".yaml";
    if (!std::filesystem::exists(path))
      return {station::Outcome::kRefused, "no set named '" + name + "'"};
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
  std::string store_dir_;
};

// The newest display samples (idl/Monitor.idl: 30 Hz, each a mean over its period, from the
// washout and the platform), for the streams: the readers' callbacks store them, the HTTP
// threads read them (each under the lock for a copy only). No loop-rate stream is read here.
class MonitorTap {
 public:
  explicit MonitorTap(bus::Participant& part)
      : cues_(part, bus::topic::kCueMonitor, "stream_latest_be",
              [this](const msg::CueMonitor& m) {
                std::lock_guard<std::mutex> lk(m_);
                cues_s_ = m;
                have_cues_ = true;
                ++seq_;
              }),
        base_(part, bus::topic::kBaseMonitor, "stream_latest_be",
              [this](const msg::BaseMonitor& m) {
                std::lock_guard<std::mutex> lk(m_);
                base_s_ = m;
                have_base_ = true;
                ++seq_;
              }) {}
  ~MonitorTap() {
    cues_.stop();
    base_.stop();
  }
  // Samples taken so far (either stream).
  unsigned long long seq() {
    std::lock_guard<std::mutex> lk(m_);
    return seq_;
  }
  // One stream event's data: the washout's part (aircraft, simulator) and the platform's
  // (achieved, platform), each null until its first sample.
  json sample() {
    std::lock_guard<std::mutex> lk(m_);
    const msg::CueMonitor& c = cues_s_;
    const msg::BaseMonitor& b = base_s_;
    json e{{"t", have_cues_ ? c.header().sample_time_s() : b.header().sample_time_s()},
           {"aircraft", nullptr},
           {"simulator", nullptr},
           {"achieved", nullptr},
           {"platform", nullptr}};
    if (have_cues_) {
      e["aircraft"] = {{"f", array_of(c.aircraft_force().data(), 3)},
                       {"w", array_of(c.aircraft_rate().data(), 3)}};
      e["simulator"] = {{"f", array_of(c.pilot_force().data(), 3)},
                        {"w", array_of(c.body_rate().data(), 3)},
                        {"position", array_of(c.position().data(), 3)},
                        {"attitude", array_of(c.attitude().data(), 3)}};
    }
    if (have_base_) {
      e["achieved"] = {{"f", array_of(b.pilot_force().data(), 3)},
                       {"w", array_of(b.body_rate().data(), 3)}};
      e["platform"] = {{"t", b.header().sample_time_s()},  // of the command it followed
                       {"mode", platform::mode_name(static_cast<platform::Mode>(b.mode()))},
                       {"measured", array_of(b.measured().data(), 6)},
                       {"position", array_of(b.position().data(), 3)},
                       {"attitude", array_of(b.attitude().data(), 3)}};
    }
    return e;
  }

 private:
  std::mutex m_;
  msg::CueMonitor cues_s_;
  msg::BaseMonitor base_s_;
  bool have_cues_ = false, have_base_ = false;
  unsigned long long seq_ = 0;
  bus::Reader<msg::CueMonitor, msg::CueMonitorPubSubType> cues_;
  bus::Reader<msg::BaseMonitor, msg::BaseMonitorPubSubType> base_;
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

// The page's files: installed beside the executable (PREFIX/share/motioncue/web), else the
// source tree's (a build).
std::string default_web_dir() {
  const std::string installed = service::own_dir() + "/../share/motioncue/web";
  return std::filesystem::exists(installed + "/station.html") ? installed : MOTIONCUE_WEB_DIR;
}

// $XDG_DATA_HOME/motioncue/sets, else ~/.local/share/motioncue/sets.
std::string default_store_dir() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  const std::string base =
      xdg && *xdg ? xdg : std::string(home && *home ? home : ".") + "/.local/share";
  return base + "/motioncue/sets";
}

struct Options {
  std::string listen, host, token, cert, key, web, store_dir;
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
  o.store_dir = args.get("--store-dir");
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
        bus_(link_, o_.store_dir),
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
    lengthen_backlog(o_.port);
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
  MonitorTap tap_;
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
  // A thread per connection, at most kMaxConnections; streams take at most kMaxStreams.
  s.new_task_queue = [] { return new ConnectionPool; };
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

// Server-sent events: the newest display sample at most 30 a second (a slot every 1/30 s, sent
// when a sample came since the last), and a keep-alive (the newest again, "fresh": false) after
// half a second without one; at most kMaxStreams streams.
// Each ends when its client goes, or stops reading (a write that waits 2 s on a full socket
// buffer ends it: the thread is free).
void StationNode::stream(const httplib::Request&, httplib::Response& res) {
  if (streams_.load() >= kMaxStreams) {
    res.status = 503;
    res.set_content(R"({"error": "too many streams"})", "application/json");
    return;
  }
  ++streams_;
  res.set_header("Cache-Control", "no-store");
  struct Pace {
    unsigned long long seen = 0;
    std::chrono::steady_clock::time_point slot = std::chrono::steady_clock::now(), sent_at;
  };
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, pace = Pace{}](std::size_t, httplib::DataSink& sink) mutable {
        // Woken once a slot (30 a second), not on every sample: the newest, if new.
        const auto period = std::chrono::microseconds(1'000'000 / 30);
        for (;;) {
          pace.slot += period;
          const auto now = std::chrono::steady_clock::now();
          if (pace.slot < now) pace.slot = now;  // no catching up after a stall
          std::this_thread::sleep_until(pace.slot);
          if (stopping_) return false;
          const unsigned long long seq = tap_.seq();
          const bool fresh = seq != pace.seen;
          if (!fresh && pace.slot - pace.sent_at < std::chrono::milliseconds(500)) continue;
          pace.seen = seq;
          pace.sent_at = pace.slot;
          json e = tap_.sample();
          e["fresh"] = fresh;
          const std::string line = "data: " + e.dump() + "\n\n";
          return sink.write(line.data(), line.size());
        }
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
  raise_open_files();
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
            .option("--web", "DIR", "the page's files", default_web_dir())
            .option("--store-dir", "DIR", "where the page stores sets (NAME.yaml)",
                    default_store_dir());
      },
      run, [](const cli::Args& a) { options_of(a); });
}
