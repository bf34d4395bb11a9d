// The browser station's API without DDS: a bus spy records what would be sent. The token on
// every request (401, nothing sent), the first visit's cookies, commands as POSTs only and from
// the station's own origin, bad bodies refused with reasons, parameters checked against the
// schema before sending, answers passed on, the POST rate bounded, and the stream decimated.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "motioncue/station/api.hpp"

namespace motioncue::station {
namespace {

const std::string kToken = "0123456789abcdef0123456789abcdef";
const std::string kOrigin = "http://127.0.0.1:8080";

struct Spy final : Bus {
  nlohmann::json state() override { return {{"mode", "PARKED"}}; }
  nlohmann::json params() override { return nlohmann::json::array(); }
  nlohmann::json history() override { return nlohmann::json::array(); }
  nlohmann::json sets() override {
    return {{"shipped", {"CW"}}, {"stored", nlohmann::json::array()}};
  }
  Answer motion(const std::string& c, const std::string& source) override {
    sent.push_back("motion " + c + " (" + source + ")");
    return answer;
  }
  Answer flight(const std::string& c, const std::string& s, const std::string&) override {
    sent.push_back("flight " + c + (s.empty() ? "" : " " + s));
    return answer;
  }
  Answer params(const ParamChange& c, const std::string&) override {
    const char* kinds[] = {"set", "load", "store", "pilot"};
    std::string what = std::string("params ") + kinds[static_cast<int>(c.kind)];
    for (const auto& [n, v] : c.values) what += " " + n + "=" + std::to_string(v);
    sent.push_back(what + (c.name.empty() ? "" : " " + c.name) + (c.replace ? " replace" : ""));
    return answer;
  }
  std::vector<std::string> sent;
  Answer answer{Outcome::kAccepted, ""};
};

struct StationApi : ::testing::Test {
  StationApi() : api(options(), spy, [] { return std::string("a1b2c3d4"); }) {}
  static ApiOptions options() {
    ApiOptions o;
    o.token = kToken;
    o.origins = {kOrigin};
    o.files["/"] = {"text/html", "<html>station</html>"};
    return o;
  }
  Request post(const std::string& path, const std::string& body) {
    Request r;
    r.method = "POST";
    r.path = path;
    r.body = body;
    r.remote = "127.0.0.1";
    r.headers = {{"cookie", "motioncue_token=" + kToken + "; motioncue_session=a1b2c3d4"},
                 {"origin", kOrigin},
                 {"content-type", "application/json"}};
    return r;
  }
  Response send(const Request& r) { return api.handle(r, t += 1.0); }
  Spy spy;
  Api api;
  double t = 0;
};

TEST_F(StationApi, WithoutTheTokenEveryRequestIs401AndNothingIsSent) {
  for (const std::string path : {"/", "/api/state", "/api/params", "/api/history"}) {
    Request r;
    r.method = "GET";
    r.path = path;
    EXPECT_EQ(send(r).status, 401) << path;
    r.headers["cookie"] = "motioncue_token=" + kToken.substr(0, 31) + "0";
    EXPECT_EQ(send(r).status, 401) << path << ", a wrong token";
    r.headers = {{"authorization", "Bearer " + kToken + "x"}};
    EXPECT_EQ(send(r).status, 401) << path << ", a longer one";
  }
  for (const std::string path : {"/api/motion", "/api/flight", "/api/params"}) {
    Request r = post(path, R"({"command": "emergency_stop"})");
    r.headers.erase("cookie");
    EXPECT_EQ(send(r).status, 401) << path;
    r.headers["authorization"] = "Bearer wrong";
    EXPECT_EQ(send(r).status, 401) << path;
  }
  EXPECT_TRUE(spy.sent.empty());
  Request q;
  q.method = "GET";
  q.path = "/";
  q.query["token"] = "nope";
  EXPECT_EQ(send(q).status, 401) << "a wrong token in the URL";
}

TEST_F(StationApi, TheFirstVisitSetsHttpOnlyStrictCookiesAndServesThePage) {
  Request r;
  r.method = "GET";
  r.path = "/";
  r.query["token"] = kToken;
  const Response out = send(r);
  ASSERT_EQ(out.status, 200);
  EXPECT_EQ(out.body, "<html>station</html>");
  int cookies = 0;
  for (const auto& [k, v] : out.headers) {
    if (k != "Set-Cookie") continue;
    ++cookies;
    EXPECT_NE(v.find("; HttpOnly; SameSite=Strict"), std::string::npos) << v;
  }
  EXPECT_EQ(cookies, 2) << "the token and the session";
  Request again;
  again.method = "GET";
  again.path = "/api/state";
  again.headers["cookie"] = "motioncue_token=" + kToken;
  EXPECT_EQ(send(again).status, 200) << "the cookie is enough from then on";
  again.headers = {{"authorization", "Bearer " + kToken}};
  EXPECT_EQ(send(again).status, 200) << "and a bearer header is too";
}

TEST_F(StationApi, CommandsArePostsFromTheStationsOwnOriginOnly) {
  Request g;
  g.method = "GET";
  g.path = "/api/motion";
  g.headers["cookie"] = "motioncue_token=" + kToken;
  EXPECT_EQ(send(g).status, 405) << "nothing changes on a GET";
  Request r = post("/api/motion", R"({"command": "engage"})");
  r.headers["origin"] = "http://evil.example";
  EXPECT_EQ(send(r).status, 403);
  r.headers.erase("origin");
  EXPECT_EQ(send(r).status, 403) << "a cookie's POST must say where it comes from";
  r.headers.erase("cookie");
  r.headers["authorization"] = "Bearer " + kToken;
  EXPECT_EQ(send(r).status, 200) << "a tool with the bearer token need not";
  EXPECT_EQ(spy.sent, std::vector<std::string>{"motion engage (bearer client from 127.0.0.1)"});
}

TEST_F(StationApi, BadBodiesGet4xxWithTheReasonAndNothingIsSent) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"/api/motion", "{"},
      {"/api/motion", "[]"},
      {"/api/motion", R"({"command": "launch"})"},
      {"/api/motion", R"({"command": 3})"},
      {"/api/motion", R"({"command": "engage", "force": true})"},
      {"/api/motion", R"({})"},
      {"/api/flight", R"({"command": "scenario"})"},
      {"/api/flight", R"({"command": "freeze", "scenario": "x"})"},
      {"/api/flight", R"({"command": "scenario", "scenario": ""})"},
      {"/api/flight", R"({"command": "scenario", "scenario": "a\nb"})"},
      {"/api/params", R"({})"},
      {"/api/params", R"({"load": "CW", "pilot": "x"})"},
      {"/api/params", R"({"set": {"sway_roll.nothing": 1}})"},
      {"/api/params", R"({"set": {"sway_roll.G1": "one"}})"},
      {"/api/params", R"({"set": {}})"},
      {"/api/params", R"({"store": "../../etc/motioncue/x"})"},  // a name, never a path
      {"/api/params", R"({"load": "/etc/passwd"})"},
      {"/api/params", R"({"load": "my.set"})"},
      {"/api/params", R"({"store": ""})"},
      {"/api/params", R"({"load": "CW", "replace": true})"},
      {"/api/params", R"({"store": "mine", "replace": 1})"},
      {"/api/params", R"({"store": "mine", "replace": true, "pilot": "x"})"},
  };
  for (const auto& [path, body] : bad) {
    const Response out = send(post(path, body));
    EXPECT_EQ(out.status, 400) << path << " " << body;
    EXPECT_NE(out.body.find("\"error\""), std::string::npos) << out.body;
  }
  Request r = post("/api/motion", R"({"command": "park"})");
  r.headers["content-type"] = "text/plain";
  EXPECT_EQ(send(r).status, 415);
  r = post("/api/motion", std::string(20000, ' '));
  EXPECT_EQ(send(r).status, 413);
  EXPECT_TRUE(spy.sent.empty());
  const Response why = send(post("/api/motion", R"({"command": "engage", "force": true})"));
  EXPECT_NE(why.body.find("unknown field 'force'"), std::string::npos) << why.body;
}

TEST_F(StationApi, AnOutOfBoundsParameterIsRefusedBeforeSending) {
  const Response out = send(post("/api/params", R"({"set": {"sway_roll.G1": 1e9}})"));
  EXPECT_EQ(out.status, 400);
  EXPECT_NE(out.body.find("sway_roll.G1: 1000000000.0 is outside"), std::string::npos) << out.body;
  EXPECT_TRUE(spy.sent.empty());
  EXPECT_EQ(send(post("/api/params", R"({"set": {"sway_roll.G1": 0.5}})")).status, 200);
  EXPECT_EQ(spy.sent, std::vector<std::string>{"params set sway_roll.G1=0.500000"});
}

TEST_F(StationApi, ASetIsLoadedAndStoredByNameAndReplacedOnlyWhenAsked) {
  EXPECT_EQ(send(post("/api/params", R"({"load": "AW4G"})")).status, 200);
  EXPECT_EQ(send(post("/api/params", R"({"store": "pilot-a_2"})")).status, 200);
  EXPECT_EQ(send(post("/api/params", R"({"replace": true, "store": "pilot-a_2"})")).status, 200);
  EXPECT_EQ(send(post("/api/params", R"({"store": "pilot-a_2", "replace": false})")).status, 200);
  EXPECT_EQ(spy.sent,
            (std::vector<std::string>{"params load AW4G", "params store pilot-a_2",
                                      "params store pilot-a_2 replace", "params store pilot-a_2"}));
  Request r = post("/api/sets", "");
  r.method = "GET";
  const Response sets = send(r);
  EXPECT_EQ(sets.status, 200);
  EXPECT_EQ(sets.body, R"({"shipped":["CW"],"stored":[]})");
}

TEST_F(StationApi, EachCommandAnswersWithWhatTheBusGot) {
  EXPECT_EQ(send(post("/api/flight", R"({"command": "scenario", "scenario": "yaw-ramp"})")).status,
            200);
  spy.answer = {Outcome::kRefused, "emergency stop latched: reset first"};
  const Response refused = send(post("/api/motion", R"({"command": "engage"})"));
  EXPECT_EQ(refused.status, 409);
  EXPECT_NE(refused.body.find("emergency stop latched: reset first"), std::string::npos);
  spy.answer = {Outcome::kTimeout, "no answer from the platform within 5 s"};
  EXPECT_EQ(send(post("/api/motion", R"({"command": "park"})")).status, 504);
  EXPECT_EQ(spy.sent.front(), "flight scenario yaw-ramp");
  EXPECT_NE(spy.sent.back().find("(session a1b2c3d4 from 127.0.0.1)"), std::string::npos)
      << "the command names the browser session";
}

TEST_F(StationApi, PostsAreRateBounded) {
  int limited = 0;
  for (int k = 0; k < 100; ++k) {
    const Response out = api.handle(post("/api/motion", R"({"command": "park"})"), 1.0 + 0.001 * k);
    limited += out.status == 429;
  }
  EXPECT_EQ(limited, 100 - 20) << "a burst of 20, then 10 a second";
  EXPECT_EQ(spy.sent.size(), 20u);
}

TEST(Api, ATokenIsAtLeast128BitsOfHex) {
  EXPECT_TRUE(Api::valid_token(kToken));
  EXPECT_FALSE(Api::valid_token(kToken.substr(1)));
  EXPECT_FALSE(Api::valid_token("0123456789ABCDEF0123456789ABCDEF"));
}

}  // namespace
}  // namespace motioncue::station
