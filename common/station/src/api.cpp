#include "motioncue/station/api.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "motioncue/washout/param_schema.hpp"

namespace motioncue::station {

namespace {

using nlohmann::json;

constexpr const char* kTokenCookie = "motioncue_token";
constexpr const char* kSessionCookie = "motioncue_session";
constexpr std::size_t kMaxText = 255;

Response error(int status, const std::string& why) {
  Response r;
  r.status = status;
  r.body = json{{"error", why}}.dump();
  return r;
}

// Compares in time that does not depend on where they differ.
bool same(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::string header(const Request& r, const std::string& name) {
  const auto it = r.headers.find(name);
  return it == r.headers.end() ? "" : it->second;
}

std::string cookie(const Request& r, const std::string& name) {
  const std::string all = header(r, "cookie");
  std::size_t at = 0;
  while (at < all.size()) {
    const std::size_t end = std::min(all.find(';', at), all.size());
    std::string part = all.substr(at, end - at);
    part.erase(0, part.find_first_not_of(' '));
    if (part.rfind(name + "=", 0) == 0) return part.substr(name.size() + 1);
    at = end + 1;
  }
  return "";
}

// A text a command may carry: 1 to kMaxText printable ASCII characters.
bool printable(const std::string& s) {
  return !s.empty() && s.size() <= kMaxText &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

// The body's fields: exactly those allowed, each `required` present. Empty when it is so, else
// the reason.
std::string fields_of(const json& body, const std::vector<std::string>& allowed,
                      const std::vector<std::string>& required) {
  if (!body.is_object()) return "the body must be a JSON object";
  for (const auto& [k, v] : body.items())
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      return "unknown field '" + k.substr(0, 64) + "'";
  for (const std::string& k : required)
    if (!body.contains(k)) return "missing field '" + k + "'";
  return "";
}

std::string text_field(const json& body, const std::string& key, std::string* out) {
  if (!body[key].is_string()) return "'" + key + "' must be a string";
  *out = body[key].get<std::string>();
  if (!printable(*out))
    return "'" + key + "' must be 1 to " + std::to_string(kMaxText) + " printable characters";
  return "";
}

Response answered(const Answer& a) {
  Response r;
  switch (a.outcome) {
    case Outcome::kAccepted:
      r.body = json{{"accepted", true}}.dump();
      break;
    case Outcome::kRefused:
      r.status = 409;
      r.body = json{{"accepted", false}, {"reason", a.reason}}.dump();
      break;
    case Outcome::kTimeout:
      r.status = 504;
      r.body = json{{"accepted", false}, {"reason", a.reason}}.dump();
      break;
  }
  return r;
}

// A set request's values, checked against the schema: the change, or the reason.
std::string set_values(const json& set, ParamChange& c) {
  if (!set.is_object() || set.empty() || set.size() > 64)
    return "'set' must be an object of 1 to 64 parameters";
  for (const auto& [name, v] : set.items()) {
    const washout::ParamSpec* s = washout::ParamSchema::instance().find(name);
    if (!s) return "no parameter named '" + name.substr(0, 64) + "'";
    if (!v.is_number()) return name + ": the value must be a number";
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < s->min || x > s->max) {
      json bounds = {s->min, s->max};
      return name + ": " + json(x).dump() + " is outside " + bounds.dump() + " " + s->unit;
    }
    c.values.emplace_back(name, x);
  }
  return "";
}

}  // namespace

bool set_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

Api::Api(ApiOptions o, Bus& bus, std::function<std::string()> new_session)
    : o_(std::move(o)), bus_(bus), new_session_(std::move(new_session)), bucket_(o_.burst) {}

bool Api::valid_token(const std::string& t) {
  return t.size() >= 32 && std::all_of(t.begin(), t.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

bool Api::authorized(const Request& r) const {
  const std::string bearer = header(r, "authorization");
  if (bearer.rfind("Bearer ", 0) == 0) return same(bearer.substr(7), o_.token);
  return same(cookie(r, kTokenCookie), o_.token);
}

std::string Api::source_of(const Request& r) const {
  const std::string s = cookie(r, kSessionCookie);
  const bool ok = !s.empty() && s.size() <= 32 &&
                  std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(c) != 0; });
  return (ok ? "session " + s : std::string("bearer client")) + " from " + r.remote.substr(0, 48);
}

Response Api::handle(const Request& r, double now_s) {
  Response out = route(r, now_s);
  out.headers.emplace_back("Cache-Control", "no-store");
  out.headers.emplace_back("X-Content-Type-Options", "nosniff");
  if (out.status >= 400 && out.status < 500) ++refused_;
  return out;
}

Response Api::first_visit(const Request& r) {
  const auto page = o_.files.find("/");
  if (page == o_.files.end()) return error(404, "no page");
  Response out;
  out.content_type = page->second.first;
  out.body = page->second.second;
  const std::string attrs =
      "; Path=/; HttpOnly; SameSite=Strict" + std::string(o_.secure_cookie ? "; Secure" : "");
  out.headers.emplace_back("Set-Cookie", std::string(kTokenCookie) + "=" + o_.token + attrs);
  std::string session = cookie(r, kSessionCookie);
  if (session.empty()) session = new_session_();
  out.headers.emplace_back("Set-Cookie", std::string(kSessionCookie) + "=" + session + attrs);
  return out;
}

bool Api::take_post(double now_s) {
  std::lock_guard<std::mutex> lk(bucket_m_);
  if (!bucket_started_) bucket_t_ = now_s, bucket_started_ = true;
  bucket_ = std::min(o_.burst, bucket_ + (now_s - bucket_t_) * o_.posts_per_s);
  bucket_t_ = now_s;
  if (bucket_ < 1) return false;
  bucket_ -= 1;
  return true;
}

Response Api::route(const Request& r, double now_s) {
  const auto q = r.query.find("token");
  if (r.method == "GET" && r.path == "/" && q != r.query.end() && same(q->second, o_.token))
    return first_visit(r);
  if (!authorized(r)) return error(401, "the station's token is needed (open the URL it printed)");
  const bool get = r.method == "GET" || r.method == "HEAD";
  const bool is_command = r.path == "/api/motion" || r.path == "/api/flight" ||
                          (r.path == "/api/params" && r.method == "POST");
  if (get) {
    if (const auto f = o_.files.find(r.path); f != o_.files.end()) {
      Response out;
      out.content_type = f->second.first;
      out.body = f->second.second;
      return out;
    }
    if (is_command) return error(405, "commands are POSTs");
    Response out;
    if (r.path == "/api/state") return out.body = bus_.state().dump(), out;
    if (r.path == "/api/params") return out.body = bus_.params().dump(), out;
    if (r.path == "/api/history") return out.body = bus_.history().dump(), out;
    if (r.path == "/api/sets") return out.body = bus_.sets().dump(), out;
    return error(404, "no such resource");
  }
  if (r.method != "POST") return error(405, "only GET and POST");
  if (!is_command) return error(405, "nothing to POST to here");
  const std::string origin = header(r, "origin");
  const bool bearer = header(r, "authorization").rfind("Bearer ", 0) == 0;
  if ((!origin.empty() || !bearer) &&
      std::find(o_.origins.begin(), o_.origins.end(), origin) == o_.origins.end())
    return error(403, "a command from another origin ('" + origin.substr(0, 64) + "')");
  if (r.body.size() > o_.max_body) return error(413, "the body is too large");
  if (header(r, "content-type").rfind("application/json", 0) != 0)
    return error(415, "the body must be application/json");
  if (!take_post(now_s)) return error(429, "too many commands: slow down");
  json body;
  try {
    body = json::parse(r.body);
  } catch (const json::parse_error& e) {
    return error(400, std::string("the body is not JSON: ") + e.what());
  }
  return command(r, body);
}

Response Api::command(const Request& r, const json& body) {
  const std::string source = source_of(r);
  std::string why, text;
  if (r.path == "/api/motion") {
    if (!(why = fields_of(body, {"command"}, {"command"})).empty()) return error(400, why);
    if (!(why = text_field(body, "command", &text)).empty()) return error(400, why);
    if (text != "engage" && text != "park" && text != "emergency_stop" && text != "reset")
      return error(400, "'command' must be engage, park, emergency_stop or reset");
    return answered(bus_.motion(text, source));
  }
  if (r.path == "/api/flight") {
    const bool scenario = body.is_object() && body.value("command", json()) == "scenario";
    if (!(why = fields_of(body, {"command", "scenario"},
                          scenario ? std::vector<std::string>{"command", "scenario"}
                                   : std::vector<std::string>{"command"}))
             .empty())
      return error(400, why);
    if (!(why = text_field(body, "command", &text)).empty()) return error(400, why);
    if (text != "freeze" && text != "resume" && text != "scenario")
      return error(400, "'command' must be freeze, resume or scenario");
    if (!scenario && body.contains("scenario"))
      return error(400, "only a scenario takes 'scenario'");
    std::string name;
    if (scenario && !(why = text_field(body, "scenario", &name)).empty()) return error(400, why);
    return answered(bus_.flight(text, name, source));
  }
  // /api/params: exactly one of set, load, store (with replace, or not), pilot.
  if (!(why = fields_of(body, {"set", "load", "store", "pilot", "replace"}, {})).empty())
    return error(400, why);
  const bool replace = body.contains("replace");
  if (replace && !body.contains("store")) return error(400, "only a store takes 'replace'");
  if (replace && !body["replace"].is_boolean())
    return error(400, "'replace' must be true or false");
  if (body.size() != (replace ? 2u : 1u))
    return error(400, "exactly one of 'set', 'load', 'store', 'pilot'");
  ParamChange c;
  const std::string key = body.contains("store") ? "store" : body.begin().key();
  if (key == "set") {
    if (!(why = set_values(body["set"], c)).empty()) return error(400, why);
  } else {
    if (!(why = text_field(body, key, &c.name)).empty()) return error(400, why);
    c.kind = key == "load"    ? ParamChange::Kind::kLoad
             : key == "store" ? ParamChange::Kind::kStore
                              : ParamChange::Kind::kPilot;
    if (key != "pilot" && !set_name(c.name))
      return error(400, "'" + key + "' must be a set's name: 1 to 64 letters, digits, '_' or '-'");
    c.replace = replace && body["replace"].get<bool>();
  }
  return answered(bus_.params(c, source));
}

}  // namespace motioncue::station
