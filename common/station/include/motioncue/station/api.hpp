// The browser station's HTTP API, DDS-free (issue 26): every request the page or another tool
// makes is handled here, against a Bus the station node implements over DDS and the tests
// implement in memory. Plain C++ and nlohmann::json: no sockets, no clock (time is passed in),
// no file I/O (the page and its scripts are given as text).
//
// Rules, each before anything reaches the bus:
// - Every request needs the token: `Authorization: Bearer TOKEN`, the cookie the page's first
//   visit (`/?token=TOKEN`) sets (HttpOnly, SameSite=Strict), or, on that first visit only, the
//   query. Without it: 401, and nothing is sent.
// - Commands are POSTs; nothing changes on a GET. A POST that carries an Origin must come from
//   one of the station's own origins; a POST authorised by the cookie must carry one (a browser
//   always does). Otherwise 403.
// - A POST's body is JSON (Content-Type application/json), at most max_body bytes, an object
//   with exactly the fields its command takes, of the right types, values inside the schema's
//   bounds: otherwise 4xx with the reason. POSTs are rate-limited (a token bucket): 429.
// - A command answers with what the bus got: 200 accepted, 409 refused with the reason, 504 no
//   answer in time.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace motioncue::station {

struct Request {
  std::string method, path, body;
  std::string remote;                          // the client's address, for the command's source
  std::map<std::string, std::string> headers;  // names in lower case
  std::map<std::string, std::string> query;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

enum class Outcome { kAccepted, kRefused, kTimeout };
struct Answer {
  Outcome outcome = Outcome::kTimeout;
  std::string reason;
};

// A parameter request, checked: one of these.
struct ParamChange {
  enum class Kind { kSet, kLoad, kStore, kPilot } kind = Kind::kSet;
  std::vector<std::pair<std::string, double>> values;  // kSet: name and value in the file unit
  std::string name;      // kLoad, kStore: a set's name (set_name()); kPilot: a profile's name
  bool replace = false;  // kStore: replace a set stored before under that name
};

// A set's name as the station takes it: 1 to 64 letters, digits, '_' and '-' (never a path: the
// station reads and writes sets in its own directories only).
bool set_name(const std::string& name);

// What the station does on the bus. The command calls wait (bounded) for their answers and are
// made on the HTTP threads, never on a DDS callback.
class Bus {
 public:
  virtual ~Bus() = default;
  virtual nlohmann::json state() = 0;
  virtual nlohmann::json params() = 0;
  virtual nlohmann::json history() = 0;
  // The sets a load can name: {"shipped": [...], "stored": [...]}.
  virtual nlohmann::json sets() = 0;
  // command: engage, park, emergency_stop, reset. source: the session, for the services' logs.
  virtual Answer motion(const std::string& command, const std::string& source) = 0;
  // command: freeze, resume, scenario (with its name or path).
  virtual Answer flight(const std::string& command, const std::string& scenario,
                        const std::string& source) = 0;
  virtual Answer params(const ParamChange& change, const std::string& source) = 0;
};

struct ApiOptions {
  std::string token;                 // at least 32 hex digits (128 bits)
  std::vector<std::string> origins;  // the station's own, e.g. "http://127.0.0.1:8080"
  std::size_t max_body = 16 * 1024;  // bytes
  double posts_per_s = 10;           // the rate bound of POSTs, and its burst
  double burst = 20;
  bool secure_cookie = false;  // with TLS: the cookie is Secure too
  // Static content: path to (content type, body): the page at "/", its scripts and styles.
  std::map<std::string, std::pair<std::string, std::string>> files;
};

class Api {
 public:
  // new_session: a fresh random session id for a first visit (the node's, from the system's
  // random source).
  Api(ApiOptions o, Bus& bus, std::function<std::string()> new_session);

  // Thread-safe: the HTTP threads call it at once (a command waiting for its answer holds up
  // no other request).
  Response handle(const Request& r, double now_s);
  // Whether a request carries the token (the stream's check, made by the node before it
  // streams).
  bool authorized(const Request& r) const;
  // "session 1a2b3c4d from 127.0.0.1": what a command's source says of its sender.
  std::string source_of(const Request& r) const;

  static bool valid_token(const std::string& token);
  unsigned long long refused() const { return refused_.load(); }  // requests answered 4xx

 private:
  Response route(const Request& r, double now_s);
  Response command(const Request& r, const nlohmann::json& body);
  Response first_visit(const Request& r);
  bool take_post(double now_s);

  ApiOptions o_;
  Bus& bus_;
  std::function<std::string()> new_session_;
  std::mutex bucket_m_;  // the rate bound's state
  double bucket_, bucket_t_ = 0;
  bool bucket_started_ = false;
  std::atomic<unsigned long long> refused_{0};
};

}  // namespace motioncue::station
