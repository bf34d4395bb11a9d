// motioncue-flightgear: FlightGear in the loop. It takes the flight model's place in the suite.
//
// FlightGear sends motioncue's protocol (configs/flightgear/motioncue.xml) once a frame over UDP;
// this bridge listens on --listen, and each period on absolute deadlines (--rate, the washout's
// loop rate): takes every datagram waiting (flightgear::BridgeCore decodes, refuses and counts
// the bad ones, and resamples the frames onto the loop), publishes aircraft motion, and the
// flight phase on a change, an answer and twice a second. The instructor's FREEZE and RESUME set
// FlightGear's pause through its property server (--fg-props HOST:PORT) and are answered once
// FlightGear's own frames show the pause (or refused after 3 s); SCENARIO is refused: FlightGear
// flies its own aircraft.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <optional>

#include "AircraftMotionPubSubTypes.h"
#include "motioncue/flightgear/bridge.hpp"
#include "motioncue/service/flight_outputs.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/text/quote.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-flightgear";
constexpr std::size_t kMaxPerTick = 256;  // datagrams taken a period: a flood waits in the socket
constexpr std::int64_t kAnswerWithinNs = 3'000'000'000;  // FlightGear shows a pause by then

// HOST:PORT into an IPv4 address (HOST a name or a dotted quad).
sockaddr_in address_of(const std::string& what, const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error(what + " needs HOST:PORT");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  const std::string host = host_port.substr(0, colon), port = host_port.substr(colon + 1);
  if (::getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || res == nullptr)
    throw std::runtime_error(what + " " + text::quoted(host_port) + " is no address");
  sockaddr_in a{};
  std::memcpy(&a, res->ai_addr, sizeof a);
  ::freeaddrinfo(res);
  return a;
}

// The UDP socket FlightGear sends to: non-blocking, drained each period.
class Listener {
 public:
  explicit Listener(const std::string& listen) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    if (fd_ < 0) throw std::runtime_error("cannot make a UDP socket");
    const sockaddr_in a = address_of("--listen", listen);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot listen on " + listen + ": " + std::strerror(errno));
    ::fcntl(fd_, F_SETFL, O_NONBLOCK);
  }
  ~Listener() { ::close(fd_); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  // The next datagram waiting, or nothing.
  std::optional<std::size_t> next() {
    const ssize_t n = ::recv(fd_, buf_.data(), buf_.size(), MSG_TRUNC);
    if (n < 0) return std::nullopt;
    return static_cast<std::size_t>(n);  // MSG_TRUNC: a longer one's true length (refused)
  }
  const std::uint8_t* data() const { return buf_.data(); }

 private:
  int fd_;
  std::array<std::uint8_t, 65536> buf_{};
};

// FlightGear's property server (its --props=PORT): the pause set through it, a line a command.
class FgControl {
 public:
  explicit FgControl(std::string host_port) : where_(std::move(host_port)) {}
  bool configured() const { return !where_.empty(); }
  // "set /sim/freeze/master 1": true when the line was sent.
  bool pause(bool on, std::string* why) {
    if (fd_ < 0 && !connect(why)) return false;
    const std::string line = std::string("set /sim/freeze/master ") + (on ? "1" : "0") + "\r\n";
    if (::send(fd_, line.data(), line.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(line.size()))
      return true;
    ::close(fd_);
    fd_ = -1;
    *why = "the connection to FlightGear's property server (" + where_ + ") broke";
    return false;
  }
  ~FgControl() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  bool connect(std::string* why) {
    const sockaddr_in a = address_of("--fg-props", where_);
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0)
      return true;
    *why = "cannot reach FlightGear's property server at " + where_ + ": " + std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return false;
  }
  std::string where_;
  int fd_ = -1;
};

flightgear::BridgeOptions options_of(const cli::Args& args) {
  flightgear::BridgeOptions o;
  const std::string m = args.get("--resample");
  if (m != "interpolate" && m != "extrapolate")
    throw cli::UsageError("--resample is interpolate or extrapolate, not " + text::quoted(m));
  o.method = m == "interpolate" ? flightgear::Resampling::kInterpolate
                                : flightgear::Resampling::kExtrapolate;
  o.delay_s = args.get_double("--delay");
  o.horizon_s = args.get_double("--horizon");
  o.hold_s = args.get_double("--hold");
  o.fade_s = args.get_double("--fade");
  return o;
}

// The bridge: FlightGear's frames in, the washout's stream out, each period.
class FlightGearNode {
 public:
  FlightGearNode(cli::Args& args, const flightgear::BridgeOptions& opt);
  FlightGearNode(const FlightGearNode&) = delete;
  FlightGearNode& operator=(const FlightGearNode&) = delete;
  void run();  // until --seconds have passed (if given) or a stop is requested
  void report() const;

 private:
  bool done(std::int64_t now) const;
  void take_datagrams(std::int64_t now);
  void say_refusal(flightgear::Refusal r);
  bool take_commands(std::int64_t now);  // true when one was answered
  bool settle_pending(std::int64_t now);
  void publish(const flightgear::BridgeOutput& o, std::int64_t now, bool due);

  const double rate_, seconds_, wait_s_;
  const std::int64_t period_ns_;
  flightgear::BridgeCore core_;
  Listener listener_;
  FgControl control_;
  service::RealtimeStart realtime_;
  bus::Participant part_;
  service::FlightOutputs out_;
  bus::Reader<msg::FlightCommand, msg::FlightCommandPubSubType> commands_in_;
  msg::FlightCommand fc_;
  struct Pending {  // a FREEZE or RESUME sent, waiting for FlightGear to show it
    unsigned long long id;
    bool pause;
    std::int64_t by_ns;
  };
  std::optional<Pending> pending_;
  std::int64_t start_ns_ = 0, waiting_since_ns_ = 0;
  flightgear::Source was_ = flightgear::Source::kWaiting;
  unsigned long long late_ = 0;
};

FlightGearNode::FlightGearNode(cli::Args& args, const flightgear::BridgeOptions& opt)
    : rate_(args.get_double("--rate")),
      seconds_(args.get_double("--seconds")),
      wait_s_(args.get_double("--wait")),
      period_ns_(static_cast<std::int64_t>(1e9 / rate_)),
      core_(opt, service::new_epoch()),
      listener_(args.get("--listen")),
      control_(args.has("--fg-props") ? args.get("--fg-props") : ""),
      realtime_(args, kName),  // before the participant
      part_(service::participant_options(args, kName)),
      out_(part_, kName),
      commands_in_(part_, bus::topic::kFlightCommand, "command", /*listen=*/true) {
  realtime_.raise_new_threads();  // the participant's threads, not this one
  service::announce_ready(kName);
  service::raise_loop_priority(args, kName, service::kFlightPriority);
  std::printf("%s: listening for FlightGear on %s, %s\n", kName, args.get("--listen").c_str(),
              control_.configured() ? ("its property server at " + args.get("--fg-props")).c_str()
                                    : "no control of its pause (--fg-props)");
  std::fflush(stdout);
}

void FlightGearNode::run() {
  std::int64_t deadline = runtime::monotonic_ns();
  waiting_since_ns_ = deadline;
  const double dt = 1.0 / rate_;
  while (!runtime::stop_requested() && !done(deadline)) {
    runtime::sleep_until_ns(deadline);
    const std::int64_t now = runtime::monotonic_ns();
    if (now > deadline + period_ns_ / 2) ++late_;
    if (now > deadline + 5 * period_ns_) deadline = now;  // held up: on from now, no burst
    take_datagrams(now);
    bool due = take_commands(now);
    due |= settle_pending(now);
    const flightgear::BridgeOutput& o = core_.step(static_cast<double>(now) / 1e9, dt);
    publish(o, now, due);
    using flightgear::Source;
    const bool flicker = (was_ == Source::kLive && o.source == Source::kHeld) ||
                         (was_ == Source::kHeld && o.source == Source::kLive);
    if (o.source != was_ && !flicker) {  // a frame late now and then is no news
      std::printf("%s: FlightGear %s\n", kName, std::string(source_name(o.source)).c_str());
      std::fflush(stdout);
    }
    if (o.source == flightgear::Source::kLive && start_ns_ == 0) start_ns_ = now;  // flying
    was_ = o.source;
    deadline += period_ns_;
  }
}

// --seconds of flight from FlightGear's first moving frame; --wait for that frame at most.
bool FlightGearNode::done(std::int64_t now) const {
  if (start_ns_ == 0) {
    if (wait_s_ > 0 && static_cast<double>(now - waiting_since_ns_) / 1e9 > wait_s_)
      throw std::runtime_error("no moving frame from FlightGear within --wait " +
                               text::quoted(std::to_string(wait_s_)) + " s");
    return false;
  }
  return seconds_ > 0 && static_cast<double>(now - start_ns_) / 1e9 >= seconds_;
}

void FlightGearNode::take_datagrams(std::int64_t now) {
  for (std::size_t k = 0; k < kMaxPerTick; ++k) {
    const auto n = listener_.next();
    if (!n) return;
    const flightgear::Refusal r = core_.arrive(listener_.data(), std::min(*n, std::size_t{65536}),
                                               static_cast<double>(now) / 1e9);
    if (r != flightgear::Refusal::kNone) say_refusal(r);
  }
}

// The 1st, 2nd, 4th, 8th, ... of each kind: one line, never a flood.
void FlightGearNode::say_refusal(flightgear::Refusal r) {
  const auto i = static_cast<std::size_t>(r);
  const unsigned long long n = core_.counts().refused[i];
  if ((n & (n - 1)) != 0) return;
  std::printf("%s: datagram refused (%s; %llu so far of that kind)\n", kName,
              std::string(refusal_name(r)).c_str(), n);
  std::fflush(stdout);
}

bool FlightGearNode::take_commands(std::int64_t now) {
  bool any = false;
  while (commands_in_.take(fc_)) {
    any = true;
    const auto kind = fc_.kind();
    if (kind == msg::FlightCommandKind::SCENARIO) {
      out_.answer(fc_.id(), false,
                  "FlightGear flies its own aircraft: there are no scenarios to choose");
      continue;
    }
    if (kind != msg::FlightCommandKind::FREEZE && kind != msg::FlightCommandKind::RESUME) {
      out_.answer(fc_.id(), false,
                  "unknown flight command kind " + std::to_string(static_cast<int>(kind)));
      continue;
    }
    std::string why;
    if (!control_.configured()) {
      out_.answer(fc_.id(), false,
                  "no control of FlightGear's pause: start the bridge with --fg-props");
    } else if (!control_.pause(kind == msg::FlightCommandKind::FREEZE, &why)) {
      out_.answer(fc_.id(), false, why);
    } else {
      pending_ = Pending{fc_.id(), kind == msg::FlightCommandKind::FREEZE, now + kAnswerWithinNs};
      any = false;  // answered once FlightGear shows it
    }
  }
  return any;
}

bool FlightGearNode::settle_pending(std::int64_t now) {
  if (!pending_) return false;
  if (core_.any() && core_.newest().paused == pending_->pause) {
    std::printf("%s: FlightGear %s\n", kName, pending_->pause ? "paused" : "resumed");
    out_.answer(pending_->id, true, "");
  } else if (now > pending_->by_ns) {
    out_.answer(pending_->id, false,
                std::string("FlightGear did not show the ") +
                    (pending_->pause ? "pause" : "resume") + " within 3 s");
  } else {
    return false;
  }
  pending_.reset();
  return true;
}

void FlightGearNode::publish(const flightgear::BridgeOutput& o, std::int64_t now, bool due) {
  out_.motion(o.cues.t, o.cues, {o.attitude, o.airspeed, o.altitude, o.sim_time}, o.epoch, now);
  const double left = seconds_ > 0 && start_ns_ != 0
                          ? std::max(0.0, seconds_ - static_cast<double>(now - start_ns_) / 1e9)
                          : -1;
  out_.phase(o.cues,
             {o.source == flightgear::Source::kPaused,
              "flightgear (" + std::string(source_name(o.source)) + ")", left},
             now, due);
}

void FlightGearNode::report() const {
  const auto& c = core_.counts();
  using flightgear::Refusal;
  const auto refused = [&c](Refusal r) { return c.refused[static_cast<std::size_t>(r)]; };
  std::printf(
      "%s: published %llu samples; datagrams taken %llu, refused %llu (length %llu, magic %llu, "
      "version %llu, non-finite %llu); %llu with sim time standing, %llu new epochs, %llu stalls, "
      "%llu periods late\n",
      kName, out_.published(), c.taken,
      refused(Refusal::kLength) + refused(Refusal::kMagic) + refused(Refusal::kVersion) +
          refused(Refusal::kNonFinite),
      refused(Refusal::kLength), refused(Refusal::kMagic), refused(Refusal::kVersion),
      refused(Refusal::kNonFinite), c.repeats, c.epochs, c.stalls, late_);
}

int run(cli::Args& args) {
  FlightGearNode node(args, options_of(args));
  node.run();
  node.report();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName,
      "FlightGear bridge: FlightGear's frames in, aircraft motion and flight phase out.",
      [](cli::Args& a) {
        a.option("--listen", "ADDR:PORT", "where FlightGear sends motioncue's protocol",
                 "127.0.0.1:5510")
            .option("--fg-props", "HOST:PORT",
                    "FlightGear's property server (fgfs --props=PORT): FREEZE and RESUME set its "
                    "pause")
            .option("--rate", "HZ", "publication rate (the washout's loop rate)", "500")
            .option("--resample", "METHOD", "interpolate (a fixed delay) or extrapolate",
                    "interpolate")
            .option("--delay", "S", "interpolate: how far behind FlightGear the samples are read",
                    "0.05")
            .option("--horizon", "S", "extrapolate: at most this far past the newest frame", "0.05")
            .option("--hold", "S", "a gap in frames up to this is held; longer fades to rest",
                    "0.5")
            .option("--fade", "S", "how long the cues take to fade to rest, and back", "1")
            .option("--seconds", "S",
                    "stop after this long from FlightGear's first moving frame (0: run until "
                    "stopped)",
                    "0")
            .option("--wait", "S",
                    "give up (exit 1) when no moving frame has come after this long (0: never)",
                    "0")
            .flag("--realtime",
                  "SCHED_FIFO (its loop above the DDS threads) and locked memory (root or "
                  "RLIMIT_RTPRIO)")
            .range("--rate", 10, 5000, "Hz")
            .range("--delay", 0, 1, "s")
            .range("--horizon", 0, 0.5, "s")
            .range("--hold", 0, 5, "s", /*lo_open=*/true)
            .range("--fade", 0, 30, "s", /*lo_open=*/true)
            .range("--seconds", 0, 1e7, "s")
            .range("--wait", 0, 1e7, "s");
      },
      run, [](const cli::Args& a) { options_of(a); });
}
