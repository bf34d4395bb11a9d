// motioncue-console: the instructor station (the paper's menu, over DDS).
//
// Interactive (no subcommand): a status bar on the terminal's first line, fitted to its width at
// any size (items shortened, then dropped, least important first: see status_items), redrawn
// only when it changes or the terminal is resized; below it the menu. Every item shows its age
// once its source has been silent for 2 s; a fault of the base or a lost platform raises an
// alarm (highlighted, a bell each second) until acknowledged (a); an emergency stop is shown as
// such until reset. A bell each second while a parameter is being rate limited (the paper's
// auditory cue; m mutes it), with the ramp's time left on the bar.
// Emergency shutdown as in the paper: Enter alone (an empty line) at the main menu stops the
// motion (EMERGENCY_STOP straight to the platform, not via the supervisor) while the rest of the
// simulation goes on; Enter alone in a submenu returns to the main menu. Ctrl-C cancels what is
// pending (a prompt, a wait for an answer) and sends nothing new; engage asks for confirmation;
// values are checked against the schema before they are sent.
//
// The terminal is driven with a few VT100 sequences (a scroll region below the bar, save and
// restore of the cursor) and the terminal's own line editing: what DEC-compatible terminals and
// tmux do alike, with no library between the safety-relevant keys and the console (ncurses
// would take the whole screen and its own input model, readline its own Ctrl-C handling).
//
// For scripts: status, list, get NAME, set NAME VALUE, load FILE, store FILE [--force], engage,
// park, estop, reset, freeze, resume, scenario NAME|FILE, history. Exit 0 done, 1 refused or
// failed (with the reason), 2 bad usage, 3 not confirmed (no answer from the service's own writer,
// or, for a motion command, its state does not show it carried out), 4 cancelled.
//
// Each state is believed from one writer (follow::SingleWriter): a second writer, a counter gone
// back or a writer without the service's identity (--security) raises an alarm naming it, and a
// silent platform's mode shows as unknown. A command is written once the service's own reader of
// the command topic is matched, and its answer counts only from that service's state.
#include <pwd.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>

#include <fmt/format.h>
#include <mutex>
#include <sstream>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/follow/single_writer.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/console_text.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/instructor_link.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/service/stored_set.hpp"
#include "motioncue/text/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-console";

// Ctrl-C in the interactive console: cancels what is pending (never quits, never stops the
// motion by itself). SIGWINCH: the bar is fitted anew.
std::atomic<bool> g_interrupted{false}, g_resized{false};
extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
}
extern "C" void on_resize(int) {
  g_resized.store(true);
}

using service::clock_text;
using service::wall_now_ns;
using service::whoami;

using Clock = std::chrono::steady_clock;
using eprosima::fastdds::dds::SampleInfo;

using Station = service::InstructorLink;
using View = service::InstructorView;
using service::kStaleS;

// Seconds since `at`, or 0 when younger than kStaleS.
double silent_s(Clock::time_point at, Clock::time_point now) {
  const double s = std::chrono::duration<double>(now - at).count();
  return s >= kStaleS ? s : 0.0;
}

std::string age_text(double s) {
  return std::to_string(static_cast<long>(s)) + " s";
}

const washout::ParamSpec* spec_of(const std::string& name) {
  return washout::ParamSchema::instance().find(name);
}

// Value of `name` in `params` (SI), in the schema's file unit.
std::optional<double> value_of(const std::vector<msg::Param>& params, const std::string& name) {
  const auto* spec = spec_of(name);
  for (const auto& p : params)
    if (p.name() == name && spec) return spec->to_file(p.value());
  return std::nullopt;
}

// Seconds the ramp still needs: the largest distance to target over the rate limit.
double ramp_left_s(const View& v) {
  double left = 0;
  for (const std::string& n : v.status.limited()) {
    const auto* s = spec_of(n);
    const auto eff = value_of(v.status.effective(), n), tgt = value_of(v.targets.params(), n);
    if (s && eff && tgt && s->rate_limit > 0)
      left = std::max(left, std::abs(*tgt - *eff) / s->rate_limit);
  }
  return left;
}

// What the console knows beyond the view: alarms seen and acknowledged, the bell muted.
struct Alarms {
  std::uint64_t raised = 0, acknowledged = 0;  // alarms raised so far, the last acknowledged
  std::string text;                            // the latest alarm
  bool muted = false;                          // the rate-limiting bell
  bool was_fault = false, was_lost = false;
  std::uint64_t writer_alarms = 0;  // the view's writer alarms seen
  std::string refused;              // the washout's last refusal of targets, seen
  bool active() const { return raised > acknowledged; }
  // Raises an alarm on a new fault of the base, a platform gone silent, an alarm about a state's
  // writers, or targets the washout refused (from a second writer, or invalid).
  void update(const View& v, Clock::time_point now) {
    const bool fault =
        v.have_platform && static_cast<platform::Mode>(v.platform.mode()) == platform::Mode::kFault;
    const bool lost = v.have_platform && (silent_s(v.platform_at, now) > 0 || v.platform_gone);
    if (fault && !was_fault) {
      ++raised;
      text = "ALARM base FAULT at " + clock_text(wall_now_ns()) + ": " +
             service::text_of(v.platform.fault());
    }
    if (lost && !was_lost) {
      ++raised;
      text = "ALARM platform lost at " + clock_text(wall_now_ns());
    }
    if (v.have_status && v.status.rejected_reason() != refused) {
      refused = v.status.rejected_reason();
      if (!refused.empty()) {
        ++raised;
        text = "ALARM the washout refused targets at " + clock_text(wall_now_ns()) + ": " + refused;
      }
    }
    if (v.writer_alarms > writer_alarms) {
      ++raised;
      text = "ALARM " + v.writer_alarm + " at " + clock_text(wall_now_ns());
      writer_alarms = v.writer_alarms;
    }
    was_fault = fault;
    was_lost = lost;
  }
};

// The status bar's items in order, each with its rank (0 the most important): the motion mode
// and an alarm, then rate limiting, the set, what this console cannot see, the flight, the
// pilot, the schedule phase, and what the services cannot see.
std::vector<service::BarItem> status_items(const View& v, const Alarms& a, Clock::time_point now) {
  std::vector<service::BarItem> items;
  if (!v.have_platform) {
    items.push_back({"MOTION ? (NO PLATFORM)", "NO PLATFORM", 0});
  } else if (const double s = silent_s(v.platform_at, now); s > 0 || v.platform_gone) {
    // The last mode seen is not the mode now: a silent platform's is unknown.
    const std::string age = s > 0 ? " " + age_text(s) : "";
    items.push_back({"MOTION ? (PLATFORM SILENT" + age + (v.platform_gone ? ", GONE" : "") + ")",
                     "MOTION ?" + age, 0});
  } else {
    const std::string mode = platform::mode_name(static_cast<platform::Mode>(v.platform.mode()));
    std::string full = "MOTION " + mode, brief = mode;
    if (v.platform.emergency_stop()) full += " EMERGENCY STOP (6: reset)", brief += " ESTOP";
    if (v.platform.fault()[0] != '\0') full += " (" + service::text_of(v.platform.fault()) + ")";
    if (v.platform.local_stop()) full += " LOCAL STOP", brief += " LOCAL STOP";
    items.push_back({full, brief, 0});
  }
  if (a.active()) items.push_back({a.text + " (a: acknowledge)", "ALARM (a)", 0});
  if (v.have_status && v.status.rate_limiting()) {
    const double left = ramp_left_s(v);
    std::string names;
    for (std::size_t i = 0; i < v.status.limited().size() && i < 3; ++i)
      names += (i ? " " : "") + v.status.limited()[i];
    const std::string n = std::to_string(v.status.limited().size());
    const std::string when = std::to_string(static_cast<long>(std::ceil(left))) + " s left";
    items.push_back(
        {"RATE LIMITING " + n + " (" + names + "), " + when + (a.muted ? ", muted" : ""),
         "RAMP " + when, 0});
  } else if (v.have_status) {
    items.push_back({"parameters in effect", "", 4});
  } else {
    items.push_back({"no washout", "", 4});
  }
  if (v.have_status && silent_s(v.status_at, now) > 0)
    items.push_back({"washout silent " + age_text(silent_s(v.status_at, now)), "", 3});
  if (v.have_supervisor) {
    const std::string set = v.supervisor.active_set() + (v.supervisor.modified() ? "*" : "");
    const double s = silent_s(v.supervisor_at, now);
    items.push_back({"set " + set + (v.supervisor.modified() ? " (modified)" : "") +
                         (s > 0 ? ", SUPERVISOR SILENT " + age_text(s) : ""),
                     set + (s > 0 ? "? " + age_text(s) : ""), 1});
  } else {
    items.push_back({"set ? (no supervisor)", "set ?", 1});
  }
  if (!v.unseen.empty()) items.push_back({"CANNOT SEE " + v.unseen, "CANNOT SEE", 2});
  if (v.have_phase) {
    const double s = silent_s(v.phase_at, now);
    const bool frozen = v.phase.frozen();
    items.push_back({"flight " + v.phase.scenario() + (frozen ? " FROZEN" : "") +
                         (s > 0 ? ", silent " + age_text(s) : ""),
                     frozen ? "FROZEN" : "", 5});
  }
  if (v.have_supervisor) {
    items.push_back({"pilot " + v.supervisor.pilot(), "", 6});
    const std::string ph = v.supervisor.schedule_phase();
    items.push_back({"phase " + (ph.empty() ? std::string("(no schedule)") : ph), "", 7});
  }
  // Who cannot see whom (discovery), by each service's own status.
  const auto peer_unseen = [&](const char* who, const std::string& unseen) {
    if (!unseen.empty()) items.push_back({std::string(who) + " cannot see " + unseen, "", 8});
  };
  if (v.have_platform) peer_unseen("platform", service::text_of(v.platform.unseen()));
  if (v.have_phase) peer_unseen("flight", v.phase.unseen());
  if (v.have_status) peer_unseen("washout", v.status.unseen());
  if (v.have_status && !v.status.rejected_reason().empty())
    items.push_back({"WASHOUT REFUSED " + v.status.rejected_reason(), "WASHOUT REFUSED", 2});
  // Every text here came off the wire: no control character reaches the terminal.
  for (service::BarItem& item : items)
    item.full = text::escaped(item.full, 400), item.brief = text::escaped(item.brief, 120);
  return items;
}

std::string answer_prefix(int rc) {
  return rc == 1 ? "refused: " : rc == 3 ? "not confirmed: " : "";  // 4: the reason says so
}

// ---- the actions, shared by the subcommands and the menu ----

int do_set(Station& st, const std::string& typed, const std::string& text, std::ostream& out) {
  const service::NameMatch match = service::match_param(typed);
  if (!match.spec) {
    out << "refused: unknown parameter " << text::quoted(typed);
    if (!match.suggestions.empty()) {
      out << "; did you mean";
      for (const auto& n : match.suggestions) out << " " << n;
    }
    out << "\n";
    return 1;
  }
  const washout::ParamSpec& s = *match.spec;
  std::string why;
  const auto value = service::parse_value(text, s, &why);
  if (!value) {
    out << "refused: " << why << "\n";
    return 1;
  }
  st.poll();
  const auto before = value_of(st.view().targets.params(), s.name);
  msg::SetOne one;
  one.name(s.name);
  one.value(s.from_file(*value));  // SI on the wire
  msg::ParamRequest r;
  r.change().set_one(one);
  std::string reason;
  const int rc = st.request(r, &reason);
  if (rc == 0) {
    out << "applied: " << s.name << " = " << service::format_value(*value) << " "
        << service::unit_label(s.unit);
    if (before) {
      const double t = std::abs(*value - *before) / s.rate_limit;
      out << " (was " << service::format_value(*before) << "; ramping at "
          << service::format_value(s.rate_limit) << " per second, about "
          << service::format_value(std::round(t * 10) / 10) << " s)";
    }
    out << "\n";
  } else {
    out << answer_prefix(rc) << reason << "\n";
  }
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
  msg::SetAll all;
  all.set_name(f.configuration);
  all.cost_order(service::wire_cost_order(f.params.cost_order));
  service::fill_params(all.params(), f.params);  // SI, as the set file's values give it
  msg::ParamRequest r;
  r.change().set_all(std::move(all));
  std::string reason;
  const int rc = st.request(r, &reason);
  out << (rc == 0 ? "applied: set " + f.configuration + " from " + path
                  : answer_prefix(rc) + reason)
      << "\n";
  return rc;
}

bool file_exists(const std::string& path) {
  struct stat sb {};
  return ::stat(path.c_str(), &sb) == 0;
}

// Stores the supervisor's target set with who stored it, when, from which set and whether it was
// modified since. An existing file is replaced only with `force`.
int do_store(Station& st, const std::string& path, bool force, std::ostream& out) {
  if (file_exists(path) && !force) {
    out << "not stored: " << path << " exists (store FILE --force replaces it)\n";
    return 1;
  }
  if (!st.wait([](const View& v) { return v.have_targets && v.have_supervisor; },
               std::chrono::seconds(5))) {
    out << "no answer: no supervisor\n";
    return 3;
  }
  const View v = st.view();
  const config::ParamSetFile f = service::set_to_store(v, whoami(), wall_now_ns());
  try {
    config::store_param_set(path, f);
  } catch (const config::ConfigError& e) {
    out << "failed: " << e.what() << "\n";
    return 1;
  }
  out << "stored: set " << v.targets.set_name() << (v.supervisor.modified() ? " (modified)" : "")
      << " (revision " << v.targets.revision() << ") to " << path << "\n";
  return 0;
}

int do_motion(Station& st, msg::MotionCommandKind k, const char* what, std::ostream& out) {
  std::string reason;
  const auto start = Clock::now();
  const int rc = st.motion(k, &reason);
  const double total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  // From the first write to the platform's state showing it done, the writes that took, and the
  // whole wait with the search for the platform.
  const char* plural = st.last_writes() == 1 ? "" : "s";
  const std::string timing = fmt::format(
      FMT_STRING(
          " (confirmed by the platform {:.1f} ms after sending, written {} time{}, {:.0f} ms "
          "in all)"),
      st.last_ack_ms(), st.last_writes(), plural, total_ms);
  const std::string writes =
      fmt::format(FMT_STRING(" (written {} time{})"), st.last_writes(), plural);
  out << (rc == 0 ? std::string(what) + timing : answer_prefix(rc) + reason + writes) << "\n";
  return rc;
}

int do_flight(Station& st, msg::FlightCommandKind k, const std::string& what, std::ostream& out,
              const std::string& scenario = "") {
  std::string reason;
  const int rc = st.flight(k, scenario, &reason);
  out << (rc == 0 ? what : answer_prefix(rc) + reason) << "\n";
  return rc;
}

void describe(const View& v, const washout::ParamSpec& s, std::ostream& out) {
  out << service::describe_param(s, value_of(v.status.effective(), s.name),
                                 value_of(v.targets.params(), s.name));
}

// Another pilot's profile (configs/pilots/NAME.yaml on the supervisor's computer): its set and
// schedule, ramped in like any change.
int do_pilot(Station& st, const std::string& name, std::ostream& out) {
  msg::SelectPilot pilot;
  pilot.pilot(name);
  msg::ParamRequest r;
  r.change().select_pilot(pilot);
  std::string reason;
  const int rc = st.request(r, &reason);
  out << (rc == 0 ? "pilot " + name + " selected: the set ramps in" : answer_prefix(rc) + reason)
      << "\n";
  return rc;
}

int do_history(Station& st, std::ostream& out) {
  if (!st.wait([](const View& v) { return v.have_supervisor; }, std::chrono::seconds(5))) {
    out << "no answer: no supervisor\n";
    return 3;
  }
  st.wait([](const View& v) { return v.have_status; }, std::chrono::seconds(2));
  const View v = st.view();
  if (v.supervisor.history().empty()) out << "no change since the supervisor started\n";
  for (const auto& c : v.supervisor.history())
    out << clock_text(c.wall_time_ns(), "%Y-%m-%d %H:%M:%S") << "  " << text::escaped(c.what(), 200)
        << "  by " << text::escaped(c.who(), 64) << " (says " << text::escaped(c.source(), 64)
        << ")\n";
  // What the washout took, from whom: a writer other than the supervisor's shows here.
  if (!v.have_status) {
    out << "the washout's target sets: no washout status\n";
    return 0;
  }
  out << "the washout's target sets (newest last):\n";
  for (const auto& e : v.status.targets_log())
    out << clock_text(e.wall_time_ns(), "%Y-%m-%d %H:%M:%S") << "  "
        << (e.taken() ? "took" : "REFUSED") << " revision " << e.revision() << " (set "
        << text::escaped(e.set_name(), 64) << ") from " << text::escaped(e.from(), 64)
        << " (writer " << text::escaped(e.writer(), 64) << ")"
        << (e.taken() ? "" : ": " + text::escaped(e.why(), 200)) << "\n";
  return 0;
}

// ---- interactive ----

// The terminal: line 1 the status bar, lines 2.. a scroll region for the menu and answers.
class Screen {
 public:
  explicit Screen(Station& st) : st_(st) {
    size();
    std::printf("\033[2J\033[2;%dr\033[2;1H", rows_);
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
  Alarms alarms() {
    std::lock_guard<std::mutex> lk(m_);
    return alarms_;
  }
  void acknowledge() {
    std::lock_guard<std::mutex> lk(m_);
    alarms_.acknowledged = alarms_.raised;
  }
  bool toggle_mute() {
    std::lock_guard<std::mutex> lk(m_);
    return alarms_.muted = !alarms_.muted;
  }
  int columns() const { return cols_.load(); }

 private:
  void size() {
    winsize ws{};
    const bool ok = ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0;
    rows_ = ok && ws.ws_row > 3 ? ws.ws_row : 24;
    cols_ = ok && ws.ws_col > 10 ? ws.ws_col : 80;
  }
  // Every 100 ms: the bar drawn again only when its text, its highlight or the size changed; a
  // bell each second while an alarm is not acknowledged or (unless muted) a ramp runs.
  void refresh() {
    std::string drawn;
    bool drawn_alarm = false;
    auto next_bell = Clock::now();
    std::unique_lock<std::mutex> lk(m_);
    while (!done_) {
      lk.unlock();
      st_.poll();
      const View v = st_.view();
      const auto now = Clock::now();
      lk.lock();
      alarms_.update(v, now);
      const Alarms a = alarms_;
      lk.unlock();
      const bool resized = g_resized.exchange(false);
      if (resized) size();
      const std::string bar =
          service::fit_bar(status_items(v, a, now), static_cast<std::size_t>(cols_ - 2));
      const bool ramp = v.have_status && v.status.rate_limiting() && !a.muted;
      const bool bell = (a.active() || ramp) && now >= next_bell;
      if (bell) next_bell = now + std::chrono::seconds(1);
      if (bar != drawn || a.active() != drawn_alarm || resized || bell) {
        std::lock_guard<std::mutex> o(out_m_);
        std::string pad(static_cast<std::size_t>(cols_ - 2) -
                            std::min<std::size_t>(bar.size(), static_cast<std::size_t>(cols_ - 2)),
                        ' ');
        if (resized) std::printf("\0337\033[2;%dr\0338", rows_);  // the region anew, cursor kept
        std::printf("\0337\033[1;1H\033[2K%s %s%s \033[0m\0338%s",
                    a.active() ? "\033[1;37;41m" : "\033[7m", bar.c_str(), pad.c_str(),
                    bell ? "\a" : "");
        std::fflush(stdout);
        drawn = bar;
        drawn_alarm = a.active();
      }
      lk.lock();
      cv_.wait_for(lk, std::chrono::milliseconds(100), [this] { return done_; });
    }
  }
  Station& st_;
  int rows_ = 24;
  std::atomic<int> cols_{80};
  std::mutex m_, out_m_;
  std::condition_variable cv_;
  bool done_ = false;
  Alarms alarms_;
  std::thread thread_;
};

// Said below the bar, each line broken to the terminal's width: nothing wraps on its own.
void say(Screen& scr, const std::string& text) {
  const std::string t = service::wrap(text, static_cast<std::size_t>(scr.columns() - 1));
  std::lock_guard<std::mutex> o(scr.out_mutex());
  std::printf("%s", t.c_str());
  std::fflush(stdout);
}

// One line from the terminal (its own line editing), read with read(2) so that Ctrl-C (SIGINT,
// installed without SA_RESTART) interrupts it. What was typed is kept as typed: only the line's
// end is taken off. kInterrupted drops what was typed ahead.
enum class Got { kLine, kInterrupted, kEnd };
Got ask(Screen& scr, const std::string& prompt, std::string* line) {
  say(scr, prompt);
  line->clear();
  g_interrupted = false;
  while (true) {
    char c = 0;
    const ssize_t n = ::read(STDIN_FILENO, &c, 1);
    if (n == 1) {
      if (c == '\n') break;
      if (c != '\r' && line->size() < 4096) *line += c;
      continue;
    }
    if (n < 0 && errno == EINTR) {
      if (!g_interrupted) continue;  // another signal (a resize)
      ::tcflush(STDIN_FILENO, TCIFLUSH);
      say(scr, "\n");
      return Got::kInterrupted;
    }
    return Got::kEnd;
  }
  return Got::kLine;
}

// Ctrl-C at a prompt: said, nothing sent.
void cancelled(Screen& scr) {
  say(scr, "cancelled: nothing sent\n");
}

void list_params(Screen& scr, const std::string& filter) {
  std::ostringstream out;
  const auto& schema = washout::ParamSchema::instance();
  if (filter.empty()) {
    out << "parameters by group (? GROUP or ? TEXT lists them, with unit and description):\n";
    for (const auto& g : washout::ParamSchema::groups()) {
      int n = 0;
      for (const auto& s : schema.specs()) n += s.group == g;
      out << "  " << g << "  (" << n << " parameters)\n";
    }
    say(scr, out.str());
    return;
  }
  std::string f = filter;
  for (char& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::size_t width = static_cast<std::size_t>(std::max(40, scr.columns() - 1));
  int shown = 0;
  for (const auto& s : schema.specs()) {
    std::string n = s.name + " " + s.description;
    for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (n.find(f) == std::string::npos) continue;
    out << "  " << service::list_line(s, width - 2) << "\n";
    ++shown;
  }
  if (shown == 0) out << "  nothing matches '" << filter.substr(0, 40) << "'\n";
  say(scr, out.str());
}

// 1: display or change parameters until Enter alone.
void parameters(Station& st, Screen& scr) {
  std::string name, value;
  while (true) {
    const Got g = ask(scr, "parameter (? lists, Enter: back): ", &name);
    if (g == Got::kInterrupted) return cancelled(scr);
    if (g == Got::kEnd || name.empty()) return;
    if (name[0] == '?') {
      std::string f = name.substr(1);
      while (!f.empty() && f.front() == ' ') f.erase(f.begin());
      list_params(scr, f);
      continue;
    }
    const service::NameMatch m = service::match_param(name);
    if (!m.spec) {
      std::string text = "unknown parameter " + text::quoted(name);
      if (!m.suggestions.empty()) {
        text += "; did you mean:";
        for (const auto& n : m.suggestions) text += " " + n;
      }
      say(scr, text + "\n");
      continue;
    }
    st.poll();
    std::ostringstream out;
    describe(st.view(), *m.spec, out);
    say(scr, out.str());
    const std::string unit = service::unit_label(m.spec->unit);
    const Got gv =
        ask(scr, "new value of " + m.spec->name + " in " + unit + " (Enter: back): ", &value);
    if (gv == Got::kInterrupted) return cancelled(scr);
    if (gv == Got::kEnd || value.empty()) continue;
    std::ostringstream res;
    do_set(st, m.spec->name, value, res);
    say(scr, res.str());
  }
}

// A yes asked for, typed in full: anything else, Enter or Ctrl-C, is a no.
bool confirm(Screen& scr, const std::string& question) {
  std::string line;
  const Got g = ask(scr, question + " (type yes; anything else: no): ", &line);
  return g == Got::kLine && line == "yes";
}

// What a command acts with: the station, the screen in the interactive menu (null for a
// subcommand), --force, and where its answer goes.
struct Ctx {
  Station& st;
  Screen* scr;
  bool force;
  std::ostream& out;
};

int do_status(Station& st, std::ostream& out) {
  st.wait(
      [](const View& v) {
        return v.have_platform && v.have_supervisor && v.have_status && v.have_phase;
      },
      std::chrono::seconds(3));
  const View v = st.view();
  out << service::fit_bar(status_items(v, Alarms{}, Clock::now()), 10000) << "\n";
  return v.have_platform || v.have_supervisor ? 0 : 3;
}

// Every parameter, or the one named.
int do_list(Station& st, const std::string* name, std::ostream& out) {
  const washout::ParamSpec* one = nullptr;
  if (name != nullptr) {
    const service::NameMatch m = service::match_param(*name);
    if (!m.spec) {
      out << "unknown parameter " << text::quoted(*name) << "\n";
      return 1;
    }
    one = m.spec;
  }
  if (!st.wait([](const View& v) { return v.have_targets && v.have_status; },
               std::chrono::seconds(5))) {
    out << "no answer: no supervisor or washout\n";
    return 3;
  }
  const View v = st.view();
  for (const auto& s : washout::ParamSchema::instance().specs())
    if (!one || &s == one) describe(v, s, out);
  return 0;
}

// A store from the menu asks before it replaces a file; a subcommand needs --force.
int store_command(Ctx& c, const std::string& path) {
  bool force = c.force;
  if (c.scr != nullptr && file_exists(path)) {
    force = confirm(*c.scr, path + " exists: replace it?");
    if (!force) {
      c.out << "not stored\n";
      return 1;
    }
  }
  return do_store(c.st, path, force, c.out);
}

// One row per instructor command: its subcommand (its arguments and help), its key in the
// interactive menu (with the argument it asks for and a yes it wants first), and what it does.
// The subcommands, the menu and the help all come from this table.
struct Command {
  const char* word;   // the subcommand; empty for a menu-only entry
  const char* args;   // its arguments, for the help and their count
  const char* help;   // the help's text (a new line continues it)
  char key;           // the menu key; 0 when not in the menu
  const char* label;  // the menu's text, and its short form below 80 columns
  const char* short_label;
  const char* prompt;   // menu: the argument asked for; nullptr when none
  const char* confirm;  // menu: the question a yes is wanted for first; nullptr when none
  const char* refused;  // menu: said when that yes is not given
  int (*act)(Ctx&, const std::vector<std::string>&);
};

using Kind = msg::MotionCommandKind;
using FKind = msg::FlightCommandKind;
const std::string kScenarioLoaded = " loaded: the cues fade to rest, then it starts";

const std::vector<Command>& commands() {
  static const std::vector<Command> table{
      {"status", "", "motion mode, active set, pilot, phase, rate limiting", 0, "", "", nullptr,
       nullptr, nullptr, [](Ctx& c, const auto&) { return do_status(c.st, c.out); }},
      {"list", "", "every parameter: present value, target, bounds, rate limit", 0, "", "", nullptr,
       nullptr, nullptr, [](Ctx& c, const auto&) { return do_list(c.st, nullptr, c.out); }},
      {"get", "NAME", "one parameter (any letter case)", 0, "", "", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto& w) { return do_list(c.st, &w[0], c.out); }},
      {"set", "NAME VALUE", "change one parameter (in its file unit; checked first)", 0, "", "",
       nullptr, nullptr, nullptr,
       [](Ctx& c, const auto& w) { return do_set(c.st, w[0], w[1], c.out); }},
      {"", "", "", '1', "display/change a parameter", "parameter", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) { return parameters(c.st, *c.scr), 0; }},
      {"load", "FILE.yaml", "make a complete set the target", '2', "load a complete set from file",
       "load", "file to load (Enter: back): ", nullptr, nullptr,
       [](Ctx& c, const auto& w) { return do_load(c.st, w[0], c.out); }},
      {"store", "FILE.yaml",
       "write the complete target set to a file, with who, when\nand its base set (--force "
       "replaces an existing file)",
       '3', "store the complete set to file", "store", "file to store (Enter: back): ", nullptr,
       nullptr, [](Ctx& c, const auto& w) { return store_command(c, w[0]); }},
      {"history", "",
       "the supervisor's latest changes and the washout's target sets: when,\nwhat, who", 'h',
       "change history", "history", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) { return do_history(c.st, c.out); }},
      {"pilot", "NAME",
       "another pilot's profile (set and schedule) from the\nsupervisor computer's configs/pilots/",
       'p', "choose a pilot", "pilot", "pilot profile on the supervisor's computer (Enter: back): ",
       nullptr, nullptr, [](Ctx& c, const auto& w) { return do_pilot(c.st, w[0], c.out); }},
      {"engage", "", "engage the motion base (a motion command, straight to the platform)", '4',
       "engage motion (asks)", "engage", nullptr, "engage the motion base?",
       "not engaged: nothing sent",
       [](Ctx& c, const auto&) { return do_motion(c.st, Kind::ENGAGE, "engaging", c.out); }},
      {"park", "", "park the motion base", '5', "park motion", "park", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) { return do_motion(c.st, Kind::PARK, "parking", c.out); }},
      {"estop", "", "emergency stop (in the menu: Enter alone)", 0, "", "", nullptr, nullptr,
       nullptr,
       [](Ctx& c, const auto&) {
         return do_motion(
             c.st, Kind::EMERGENCY_STOP,
             c.scr ? "MOTION STOPPED (emergency stop sent to the platform)" : "MOTION STOPPED",
             c.out);
       }},
      {"reset", "", "clear a fault or a latched emergency stop", '6',
       "reset a fault or emergency stop", "reset", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) { return do_motion(c.st, Kind::RESET_FAULT, "reset", c.out); }},
      {"freeze", "", "freeze the flight (the cues fade to rest)", '7', "freeze the flight",
       "freeze", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) { return do_flight(c.st, FKind::FREEZE, "flight frozen", c.out); }},
      {"resume", "", "resume the flight", '8', "resume the flight", "resume", nullptr, nullptr,
       nullptr,
       [](Ctx& c, const auto&) { return do_flight(c.st, FKind::RESUME, "flight resumed", c.out); }},
      {"scenario", "NAME|FILE",
       "fly another scenario (a name in the flight computer's\nconfigs/scenarios/, or a file "
       "there), after a fade to rest",
       '9', "fly another scenario", "scenario",
       "scenario name or file on the flight computer (Enter: back): ", nullptr, nullptr,
       [](Ctx& c, const auto& w) {
         return do_flight(c.st, FKind::SCENARIO, "scenario " + w[0] + kScenarioLoaded, c.out, w[0]);
       }},
      {"", "", "", 'a', "acknowledge the alarm", "ack alarm", nullptr, nullptr, nullptr,
       [](Ctx& c, const auto&) {
         return c.scr->acknowledge(), c.out << "alarm acknowledged\n", 0;
       }},
      {"", "", "", 'm', "mute/unmute the rate-limiting bell", "mute bell", nullptr, nullptr,
       nullptr,
       [](Ctx& c, const auto&) {
         c.out << (c.scr->toggle_mute() ? "rate-limiting bell muted\n" : "rate-limiting bell on\n");
         return 0;
       }},
  };
  return table;
}

std::size_t arg_count(const Command& c) {
  std::istringstream in(c.args);
  std::size_t n = 0;
  for (std::string w; in >> w;) ++n;
  return n;
}

// The subcommands' help, from the table.
std::string subcommand_help() {
  std::string h = "subcommands (none: the interactive menu):\n";
  for (const Command& c : commands()) {
    if (*c.word == '\0') continue;
    std::string head = std::string("  ") + c.word + (*c.args ? std::string(" ") + c.args : "");
    head.resize(std::max<std::size_t>(head.size() + 1, 23), ' ');
    std::string text = c.help;
    for (std::size_t at = 0; (at = text.find('\n', at)) != std::string::npos; at += 24)
      text.insert(at + 1, std::string(23, ' '));
    h += head + text + "\n";
  }
  return h + "exit codes: 0 done, 1 refused or failed, 2 bad usage, 3 not confirmed, 4 cancelled";
}

// The menu, from the table, its entries packed into lines of `columns`.
std::string menu_text(int columns) {
  const bool wide = columns >= 80;
  const std::size_t width = static_cast<std::size_t>(std::max(columns, 40) - 1);
  std::vector<std::string> entries;
  for (const Command& c : commands())
    if (c.key != 0)
      entries.push_back(std::string(1, c.key) + (wide ? "  " : " ") +
                        (wide ? c.label : c.short_label));
  entries.push_back(wide ? "q  quit the console (motion goes on)" : "q quit");
  std::string out = "\nmotioncue instructor station\n", line;
  for (const std::string& e : entries) {
    if (!line.empty() && line.size() + 3 + e.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "  " : "   ") + e;
  }
  return out + line + "\n  Enter alone stops the motion; Ctrl-C cancels what is pending.\n";
}

const Command* find_command(const std::string& word, char key) {
  for (const Command& c : commands())
    if ((!word.empty() && word == c.word) || (key != 0 && key == c.key)) return &c;
  return nullptr;
}

int subcommand(Station& st, const cli::Args& args) {
  const std::vector<std::string>& w = args.rest();
  const Command* c = find_command(w[0], 0);
  if (c == nullptr)
    throw cli::UsageError("unknown subcommand " + text::quoted(w[0]) + " (see --help)");
  if (w.size() != arg_count(*c) + 1)
    throw cli::UsageError(w[0] + " takes " + std::to_string(arg_count(*c)) + " argument(s)");
  Ctx ctx{st, nullptr, args.has("--force"), std::cout};
  return c->act(ctx, std::vector<std::string>(w.begin() + 1, w.end()));
}

// A menu entry: its argument asked for, its yes, then what it does. False when it prints
// nothing more (it went back, or was cancelled).
bool menu_entry(Ctx& ctx, const Command& c) {
  std::vector<std::string> args;
  if (c.prompt != nullptr) {
    std::string line;
    const Got g = ask(*ctx.scr, c.prompt, &line);
    if (g == Got::kInterrupted) cancelled(*ctx.scr);
    if (g != Got::kLine || line.empty()) return false;
    args.push_back(line);
  }
  if (c.confirm != nullptr && !confirm(*ctx.scr, c.confirm)) {
    say(*ctx.scr, std::string(c.refused) + "\n");
    return false;
  }
  c.act(ctx, args);
  return true;
}

int interactive(Station& st) {
  Screen scr(st);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;  // no SA_RESTART: a read at a prompt returns
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sa.sa_handler = on_resize;
  sigaction(SIGWINCH, &sa, nullptr);
  st.on_waiting([&](const std::string& text) { say(scr, text); });
  std::string choice;
  while (true) {
    say(scr, menu_text(scr.columns()));
    const Got g = ask(scr, "> ", &choice);
    if (g == Got::kEnd || (g == Got::kLine && choice == "q")) return 0;
    if (g == Got::kInterrupted) {
      say(scr, "(nothing pending: q quits; Enter alone stops the motion)\n");
      continue;
    }
    std::ostringstream out;
    Ctx ctx{st, &scr, false, out};
    const Command* c = choice.empty()
                           ? find_command("estop", 0)  // the emergency shutdown: an empty line
                           : (choice.size() == 1 ? find_command("", choice[0]) : nullptr);
    if (c == nullptr)
      out << "no such choice " << text::quoted(choice) << " (Enter alone stops the motion)\n";
    else if (!menu_entry(ctx, *c))
      continue;
    say(scr, out.str());
  }
}

int run(cli::Args& args) {
  Station st(args, kName, std::string(kName) + " " + whoami(), [] { return g_interrupted.load(); });
  if (args.rest().empty()) return interactive(st);
  return subcommand(st, args);
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "The instructor station: parameters, sets, motion, emergency stop.",
      [](cli::Args& a) {
        a.flag("--force", "store: replace an existing file");
        a.positionals("[SUBCOMMAND ARGS...]", subcommand_help());
      },
      run);
}
