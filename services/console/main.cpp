// motioncue-console: the instructor station (the paper's menu, over DDS).
//
// Interactive (no subcommand): a status bar on the terminal's first line, always on screen
// (motion mode, active set, pilot, schedule phase, rate limiting) and a bell every second while
// any parameter is being rate limited; below it the menu: display or change any parameter, load
// a complete set from file, store the complete set to file, engage, park, reset a fault, freeze
// and resume the flight, fly another scenario.
// Emergency shutdown as in the paper: Enter with no answer returns to the main menu; Enter with
// no answer at the main menu stops the motion (EMERGENCY_STOP straight to the platform, not via
// the supervisor) while the rest of the simulation goes on.
//
// For scripts: status, list, get NAME, set NAME VALUE, load FILE, store FILE, engage, park,
// estop, reset, freeze, resume, scenario NAME|FILE. Exit 0 done, 1 refused or failed (with the
// reason), 2 bad usage, 3 no answer.
#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-console";

// Everything the console shows, refreshed from DDS by poll().
struct View {
  msg::ParamTargets targets;
  msg::ParamStatus status;
  msg::SupervisorStatus supervisor;
  msg::PlatformState platform;
  msg::FlightPhase phase;
  bool have_targets = false, have_status = false, have_supervisor = false, have_platform = false,
       have_phase = false;
  // The services this console has no DDS match with (but the platform: NO PLATFORM says it).
  std::string unseen;
};

class Station {
 public:
  explicit Station(const cli::Args& args)
      : part_(service::participant_options(args, kName)),
        targets_(part_, bus::topic::kParamTargets, "state"),
        status_(part_, bus::topic::kParamStatus, "state"),
        supervisor_(part_, bus::topic::kSupervisorStatus, "state"),
        platform_(part_, bus::topic::kPlatformState, part_.stream_profile()),
        phase_(part_, bus::topic::kFlightPhase, "state"),
        requests_(part_, bus::topic::kParamRequest, "command"),
        motion_(part_, bus::topic::kMotionCommand, "command"),
        flight_(part_, bus::topic::kFlightCommand, "command") {
    // Ids unique across console runs: wall-clock microseconds.
    next_id_ =
        static_cast<unsigned long long>(std::chrono::duration_cast<std::chrono::microseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count());
  }

  void poll() {
    std::lock_guard<std::mutex> lk(m_);
    msg::ParamTargets t;
    while (targets_.take(t)) view_.targets = t, view_.have_targets = true;
    msg::ParamStatus s;
    while (status_.take(s)) view_.status = s, view_.have_status = true;
    msg::SupervisorStatus ss;
    while (supervisor_.take(ss)) view_.supervisor = ss, view_.have_supervisor = true;
    msg::PlatformState ps;
    while (platform_.take(ps)) view_.platform = ps, view_.have_platform = true;
    msg::FlightPhase f;
    while (phase_.take(f)) view_.phase = f, view_.have_phase = true;
    view_.unseen.clear();
    for (const auto& [who, matched] : {std::pair<const char*, int>{"flight", phase_.matched()},
                                       {"washout", status_.matched()},
                                       {"supervisor", supervisor_.matched()}})
      if (matched == 0) view_.unseen += (view_.unseen.empty() ? "" : ", ") + std::string(who);
  }
  View view() {
    std::lock_guard<std::mutex> lk(m_);
    return view_;
  }
  // Polls until pred(view) or the timeout.
  bool wait(const std::function<bool(const View&)>& pred, std::chrono::milliseconds timeout,
            std::chrono::milliseconds every = std::chrono::milliseconds(10)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    do {
      poll();
      if (pred(view())) return true;
      std::this_thread::sleep_for(every);
    } while (std::chrono::steady_clock::now() < end);
    return false;
  }
  // How long the last command's acknowledgement took from its write, ms (polled every ms).
  double last_ack_ms() const { return last_ack_ms_; }

  // A parameter request, acked by the supervisor: 0 applied, 1 refused, 3 no answer.
  int request(msg::ParamRequest r, std::string* reason) {
    return send_acked(requests_, r, "supervisor", reason, [](const View& v, unsigned long long id) {
      return v.have_supervisor && v.supervisor.last_request_id() == id
                 ? std::optional<std::pair<bool, std::string>>(
                       {v.supervisor.last_request_accepted(), v.supervisor.last_request_reason()})
                 : std::nullopt;
    });
  }
  // A flight command to the flight model (freeze, resume, scenario: a file on its computer or
  // a name in its configs/scenarios/): 0 done, 1 refused, 3 no answer.
  int flight(msg::FlightCommandKind kind, const std::string& scenario, std::string* reason) {
    msg::FlightCommand c;
    c.kind(kind);
    c.scenario(scenario);
    return send_acked(flight_, c, "flight model", reason, [](const View& v, unsigned long long id) {
      return v.have_phase && v.phase.last_command_id() == id
                 ? std::optional<std::pair<bool, std::string>>(
                       {v.phase.last_command_accepted(), v.phase.last_command_reason()})
                 : std::nullopt;
    });
  }
  // A motion command to the platform directly: 0 done, 1 refused, 3 no answer.
  int motion(msg::MotionCommandKind kind, std::string* reason) {
    msg::MotionCommand c;
    c.kind(kind);
    return send_acked(
        motion_, c, "platform", reason,
        [](const View& v, unsigned long long id) {
          return v.have_platform && v.platform.last_motion_command_id() == id
                     ? std::optional<std::pair<bool, std::string>>(
                           {v.platform.last_motion_command_accepted(),
                            service::text_of(v.platform.last_motion_command_reason())})
                     : std::nullopt;
        },
        /*resend=*/true);
  }

 private:
  // Sends `m` with a fresh id to `who` and waits up to 5 s for its ack, found in the view by
  // `ack`: 0 accepted, 1 refused (reason set), 3 no answer. With `resend` (motion commands: the
  // platform answers a repeat of a command it has carried out without carrying it out again),
  // sends it again every 200 ms until it sees the answer: a write can reach only the readers
  // matched so far (another reader of the topic may have matched before the platform), and a
  // flood of other commands can overwrite the answer before it is seen.
  template <class W, class M, class Ack>
  int send_acked(W& w, M& m, const std::string& who, std::string* reason, const Ack& ack,
                 bool resend = false) {
    m.id(++next_id_);
    m.source(kName);
    if (!wait_match(w)) return no_answer(reason, "no " + who);
    const auto sent = std::chrono::steady_clock::now();
    const auto end = sent + std::chrono::seconds(5);
    const unsigned long long id = m.id();
    std::optional<std::pair<bool, std::string>> answer;
    do {
      w.write(m);
      wait([&](const View& v) { return (answer = ack(v, id)).has_value(); },
           resend ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000),
           std::chrono::milliseconds(1));
    } while (!answer && std::chrono::steady_clock::now() < end);
    if (!answer) return no_answer(reason, "the " + who + " did not answer");
    last_ack_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
    *reason = answer->second;
    return answer->first ? 0 : 1;
  }
  // Up to 10 s: discovery with DDS Security (an authentication handshake with each peer) on a
  // busy computer took more than 5.
  template <class W>
  bool wait_match(W& w) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (w.matched() < 1) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  static int no_answer(std::string* reason, const std::string& why) {
    *reason = why;
    return 3;
  }

  bus::Participant part_;
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_;
  bus::Reader<msg::ParamStatus, msg::ParamStatusPubSubType> status_;
  bus::Reader<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> supervisor_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> platform_;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase_;
  bus::Writer<msg::ParamRequest, msg::ParamRequestPubSubType> requests_;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion_;
  bus::Writer<msg::FlightCommand, msg::FlightCommandPubSubType> flight_;
  std::mutex m_;
  View view_;
  unsigned long long next_id_ = 0;
  double last_ack_ms_ = 0;
};

const washout::ParamSpec* spec_of(const std::string& name) {
  return washout::ParamSchema::instance().find(name);
}

// Value of `name` in `params` (SI), in the schema's file unit.
std::optional<double> value_of(const std::vector<msg::Param>& params, const std::string& name) {
  const auto* spec = spec_of(name);
  for (const auto& p : params)
    if (p.name() == name && spec) return p.value() / spec->to_si;
  return std::nullopt;
}

std::string status_line(const View& v) {
  std::string mode = v.have_platform
                         ? platform::mode_name(static_cast<platform::Mode>(v.platform.mode()))
                         : "NO PLATFORM";
  if (v.have_platform && v.platform.fault()[0] != '\0')
    mode += " (" + service::text_of(v.platform.fault()) + ")";
  if (v.have_platform && v.platform.local_stop()) mode += " LOCAL STOP";
  std::string s = "MOTION " + mode;
  if (v.have_phase) s += " | flight " + v.phase.scenario() + (v.phase.frozen() ? " FROZEN" : "");
  s += " | set " + (v.have_supervisor ? v.supervisor.active_set() : std::string("?"));
  s += " | pilot " + (v.have_supervisor ? v.supervisor.pilot() : std::string("?"));
  s += " | phase " + (v.have_supervisor ? v.supervisor.schedule_phase() : std::string("?"));
  if (v.have_status && v.status.rate_limiting()) {
    s += " | RATE LIMITING " + std::to_string(v.status.limited().size()) + ":";
    for (std::size_t i = 0; i < v.status.limited().size() && i < 3; ++i)
      s += " " + v.status.limited()[i];
  } else {
    s += v.have_status ? " | parameters in effect" : " | no washout";
  }
  // Who cannot see whom (discovery): this console, and each service by its own status.
  if (!v.unseen.empty()) s += " | CANNOT SEE " + v.unseen;
  const auto peer_unseen = [&](const char* who, const std::string& unseen) {
    if (!unseen.empty()) s += std::string(" | ") + who + " cannot see " + unseen;
  };
  if (v.have_platform) peer_unseen("platform", service::text_of(v.platform.unseen()));
  if (v.have_phase) peer_unseen("flight", v.phase.unseen());
  if (v.have_status) peer_unseen("washout", v.status.unseen());
  return s;
}

washout::WashoutParams params_of(const msg::ParamTargets& t) {
  washout::WashoutParams p;
  std::string why;
  service::params_from(t.params(), t.cost_order(), p, &why);
  return p;
}

// ---- the actions, shared by the subcommands and the menu ----

int do_set(Station& st, const std::string& name, const std::string& text, std::ostream& out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    out << "refused: '" << text << "' is not a number\n";
    return 1;
  }
  msg::ParamRequest r;
  r.kind(msg::ParamRequestKind::SET_ONE);
  r.name(name);
  r.value(v);
  std::string reason;
  const int rc = st.request(r, &reason);
  out << (rc == 0 ? "applied: " + name + " = " + text + " (ramping at its rate limit)"
                  : "refused: " + reason)
      << "\n";
  return rc;
}

int do_load(Station& st, const std::string& path, std::ostream& out) {
  config::ParamSetFile f;
  try {
    f = config::load_param_set(path);
  } catch (const config::ConfigError& e) {
    out << "refused: " << e.what() << "\n";
    return 1;
  }
  msg::ParamRequest r;
  r.kind(msg::ParamRequestKind::SET_ALL);
  r.set_name(f.configuration);
  r.cost_order(std::string(washout::cost_order_name(f.params.cost_order)));
  service::fill_params(r.params(), f.params);
  for (auto& p : r.params()) p.value(p.value() / spec_of(p.name())->to_si);  // file units
  std::string reason;
  const int rc = st.request(r, &reason);
  out << (rc == 0 ? "applied: set " + f.configuration + " from " + path : "refused: " + reason)
      << "\n";
  return rc;
}

int do_store(Station& st, const std::string& path, std::ostream& out) {
  if (!st.wait([](const View& v) { return v.have_targets; }, std::chrono::seconds(5))) {
    out << "no answer: no supervisor\n";
    return 3;
  }
  const View v = st.view();
  try {
    config::store_param_set(path, {v.targets.set_name(), params_of(v.targets)});
  } catch (const config::ConfigError& e) {
    out << "failed: " << e.what() << "\n";
    return 1;
  }
  out << "stored: set " << v.targets.set_name() << " (revision " << v.targets.revision() << ") to "
      << path << "\n";
  return 0;
}

int do_motion(Station& st, msg::MotionCommandKind k, const char* what, std::ostream& out) {
  std::string reason;
  const auto start = std::chrono::steady_clock::now();
  const int rc = st.motion(k, &reason);
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  char timing[96];  // from the write to the platform's acknowledgement, and with the wait for it
  std::snprintf(timing, sizeof timing, " (acknowledged %.1f ms after sending, %.0f ms in all)",
                st.last_ack_ms(), total_ms);
  out << (rc == 0 ? std::string(what) + timing : (rc == 1 ? "refused: " : "no answer: ") + reason)
      << "\n";
  return rc;
}

int do_flight(Station& st, msg::FlightCommandKind k, const std::string& what, std::ostream& out,
              const std::string& scenario = "") {
  std::string reason;
  const int rc = st.flight(k, scenario, &reason);
  out << (rc == 0 ? what : (rc == 1 ? "refused: " : "no answer: ") + reason) << "\n";
  return rc;
}

void describe(const View& v, const washout::ParamSpec& s, std::ostream& out) {
  const auto eff = value_of(v.status.effective(), s.name),
             tgt = value_of(v.targets.params(), s.name);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%-32s %-10s %-7s present %-12.6g target %-12.6g [%g, %g], %g %s/s", s.name.c_str(),
                s.symbol.c_str(), s.unit.c_str(), eff ? *eff : NAN, tgt ? *tgt : NAN, s.min, s.max,
                s.rate_limit, s.unit.c_str());
  out << buf << "\n";
}

int subcommand(Station& st, const std::vector<std::string>& w) {
  const std::string& cmd = w[0];
  auto need = [&](std::size_t n) {
    if (w.size() != n + 1)
      throw cli::UsageError(cmd + " takes " + std::to_string(n) + " argument(s)");
  };
  if (cmd == "status") {
    need(0);
    st.wait(
        [](const View& v) {
          return v.have_platform && v.have_supervisor && v.have_status && v.have_phase;
        },
        std::chrono::seconds(3));
    const View v = st.view();
    std::cout << status_line(v) << "\n";
    return v.have_platform || v.have_supervisor ? 0 : 3;
  }
  if (cmd == "list" || cmd == "get") {
    need(cmd == "get" ? 1 : 0);
    if (cmd == "get" && !spec_of(w[1])) {
      std::cout << "unknown parameter '" << w[1] << "'\n";
      return 1;
    }
    if (!st.wait([](const View& v) { return v.have_targets && v.have_status; },
                 std::chrono::seconds(5))) {
      std::cout << "no answer: no supervisor or washout\n";
      return 3;
    }
    const View v = st.view();
    for (const auto& s : washout::ParamSchema::instance().specs())
      if (cmd == "list" || s.name == w[1]) describe(v, s, std::cout);
    return 0;
  }
  if (cmd == "set") return need(2), do_set(st, w[1], w[2], std::cout);
  if (cmd == "load") return need(1), do_load(st, w[1], std::cout);
  if (cmd == "store") return need(1), do_store(st, w[1], std::cout);
  if (cmd == "engage")
    return need(0), do_motion(st, msg::MotionCommandKind::ENGAGE, "engaging", std::cout);
  if (cmd == "park")
    return need(0), do_motion(st, msg::MotionCommandKind::PARK, "parking", std::cout);
  if (cmd == "estop")
    return need(0),
           do_motion(st, msg::MotionCommandKind::EMERGENCY_STOP, "MOTION STOPPED", std::cout);
  if (cmd == "reset")
    return need(0), do_motion(st, msg::MotionCommandKind::RESET_FAULT, "fault reset", std::cout);
  if (cmd == "freeze")
    return need(0), do_flight(st, msg::FlightCommandKind::FREEZE, "flight frozen", std::cout);
  if (cmd == "resume")
    return need(0), do_flight(st, msg::FlightCommandKind::RESUME, "flight resumed", std::cout);
  if (cmd == "scenario")
    return need(1), do_flight(st, msg::FlightCommandKind::SCENARIO,
                              "scenario " + w[1] + " loaded: the cues fade to rest, then it starts",
                              std::cout, w[1]);
  throw cli::UsageError("unknown subcommand '" + cmd + "' (see --help)");
}

// ---- interactive ----

class Screen {
 public:
  explicit Screen(Station& st) : st_(st) {
    winsize ws{};
    rows_ = ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 3 ? ws.ws_row : 24;
    std::printf("\033[2J\033[2;%dr\033[2;1H", rows_);  // line 1 is the status bar; rows 2.. scroll
    std::fflush(stdout);
    thread_ = std::thread([this] { refresh(); });
  }
  ~Screen() {
    {
      std::lock_guard<std::mutex> lk(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    std::printf("\033[r\n");
    std::fflush(stdout);
  }
  std::mutex& out_mutex() { return out_m_; }

 private:
  void refresh() {
    int tick = 0;
    std::unique_lock<std::mutex> lk(m_);
    while (!done_) {
      lk.unlock();
      st_.poll();
      const View v = st_.view();
      const bool limiting = v.have_status && v.status.rate_limiting();
      {
        std::lock_guard<std::mutex> o(out_m_);
        std::printf("\0337\033[1;1H\033[2K\033[7m %s \033[0m\0338", status_line(v).c_str());
        if (limiting && tick % 5 == 0) std::printf("\a");  // the paper's auditory cue
        std::fflush(stdout);
      }
      ++tick;
      lk.lock();
      cv_.wait_for(lk, std::chrono::milliseconds(200), [this] { return done_; });
    }
  }
  Station& st_;
  int rows_ = 24;
  std::mutex m_, out_m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

std::optional<std::string> ask(Screen& scr, const std::string& prompt) {
  {
    std::lock_guard<std::mutex> o(scr.out_mutex());
    std::printf("%s", prompt.c_str());
    std::fflush(stdout);
  }
  std::string line;
  if (!std::getline(std::cin, line)) return std::nullopt;  // end of input: leave
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

void say(Screen& scr, const std::string& text) {
  std::lock_guard<std::mutex> o(scr.out_mutex());
  std::printf("%s", text.c_str());
  std::fflush(stdout);
}

int interactive(Station& st) {
  Screen scr(st);
  const char* menu =
      "\nmotioncue instructor station\n"
      "  1  display/change a parameter\n"
      "  2  load a complete set from file\n"
      "  3  store the complete set to file\n"
      "  4  engage motion      5  park motion      6  reset a fault\n"
      "  7  freeze the flight  8  resume the flight  9  fly another scenario\n"
      "  q  quit the console (motion goes on)\n"
      "  Enter alone stops the motion.\n";
  while (true) {
    say(scr, menu);
    const auto choice = ask(scr, "> ");
    if (!choice || *choice == "q") return 0;
    std::ostringstream out;
    if (choice->empty()) {  // the emergency shutdown
      do_motion(st, msg::MotionCommandKind::EMERGENCY_STOP,
                "MOTION STOPPED (emergency stop sent to the platform)", out);
    } else if (*choice == "1") {
      while (true) {
        const auto name = ask(scr, "parameter (? lists, Enter: back): ");
        if (!name || name->empty()) break;
        if (*name == "?") {
          for (const auto& s : washout::ParamSchema::instance().specs())
            out << "  " << s.name << "\n";
          say(scr, out.str());
          out.str("");
          continue;
        }
        const auto* spec = spec_of(*name);
        if (spec == nullptr) {
          say(scr, "unknown parameter '" + *name + "'\n");
          continue;
        }
        st.poll();
        describe(st.view(), *spec, out);
        say(scr, out.str());
        out.str("");
        const auto value = ask(scr, "new value in " + spec->unit + " (Enter: back): ");
        if (!value || value->empty()) break;
        do_set(st, *name, *value, out);
        say(scr, out.str());
        out.str("");
      }
      continue;
    } else if (*choice == "2" || *choice == "3") {
      const auto path = ask(
          scr, std::string("file to ") + (*choice == "2" ? "load" : "store") + " (Enter: back): ");
      if (!path || path->empty()) continue;
      if (*choice == "2")
        do_load(st, *path, out);
      else
        do_store(st, *path, out);
    } else if (*choice == "4") {
      do_motion(st, msg::MotionCommandKind::ENGAGE, "engaging", out);
    } else if (*choice == "5") {
      do_motion(st, msg::MotionCommandKind::PARK, "parking", out);
    } else if (*choice == "6") {
      do_motion(st, msg::MotionCommandKind::RESET_FAULT, "fault reset", out);
    } else if (*choice == "7") {
      do_flight(st, msg::FlightCommandKind::FREEZE, "flight frozen", out);
    } else if (*choice == "8") {
      do_flight(st, msg::FlightCommandKind::RESUME, "flight resumed", out);
    } else if (*choice == "9") {
      const auto name = ask(scr, "scenario name or file on the flight computer (Enter: back): ");
      if (!name || name->empty()) continue;
      do_flight(st, msg::FlightCommandKind::SCENARIO,
                "scenario " + *name + " loaded: the cues fade to rest, then it starts", out, *name);
    } else {
      out << "no such choice '" << *choice << "'\n";
    }
    say(scr, out.str());
  }
}

int run(cli::Args& args) {
  Station st(args);
  if (args.rest().empty()) return interactive(st);
  return subcommand(st, args.rest());
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "The instructor station: parameters, sets, motion, emergency stop.",
      [](cli::Args& a) {
        a.positionals(
            "[SUBCOMMAND ARGS...]",
            "subcommands (none: the interactive menu):\n"
            "  status               motion mode, active set, pilot, phase, rate limiting\n"
            "  list                 every parameter: present value, target, bounds, rate limit\n"
            "  get NAME             one parameter\n"
            "  set NAME VALUE       change one parameter (in its file unit)\n"
            "  load FILE.yaml       make a complete set the target\n"
            "  store FILE.yaml      write the complete target set to a file\n"
            "  engage | park | estop | reset    motion commands, straight to the platform\n"
            "  freeze | resume      freeze the flight (the cues fade to rest) or resume it\n"
            "  scenario NAME|FILE   fly another scenario (a name in the flight computer's\n"
            "                       configs/scenarios/, or a file there), after a fade to rest\n"
            "exit codes: 0 done, 1 refused or failed, 2 bad usage, 3 no answer");
      },
      run);
}
