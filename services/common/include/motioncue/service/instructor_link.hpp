// The instructor's link to the suite over DDS, shared by the terminal console and the browser
// station: every state an instructor sees, each believed from one writer (follow::SingleWriter:
// a second writer, a counter gone back or a writer without the service's identity under
// --security raises an alarm naming it), and the commands, each written once the service's own
// reader is matched and confirmed only by that service's own answer (and, for a motion command,
// its state showing it carried out).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/cli/args.hpp"
#include "motioncue/follow/single_writer.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/runtime/runtime.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/text/quote.hpp"

namespace motioncue::service {

inline constexpr double kStaleS = 2.0;  // a source silent this long shows its age
// A command is confirmed no sooner than this after its service's writer was first followed and
// after the last writer of its state matched or left (ns): long enough to see a second writer.
inline constexpr std::int64_t kObserveNs = 500'000'000;

using Clock = std::chrono::steady_clock;
using eprosima::fastdds::dds::SampleInfo;

// Everything an instructor station shows, refreshed from DDS by poll(), with when each source
// last spoke.
// Each state is believed from one writer only (follow::SingleWriter): the service's own.
struct InstructorView {
  msg::ParamTargets targets;
  msg::ParamStatus status;
  msg::SupervisorStatus supervisor;
  msg::PlatformState platform;
  msg::FlightPhase phase;
  bool have_targets = false, have_status = false, have_supervisor = false, have_platform = false,
       have_phase = false;
  Clock::time_point status_at, supervisor_at, platform_at, phase_at;
  // The writer each state was believed from (an answer counts only from the writer a command
  // was sent to), and whether that writer left (its DDS match ended).
  follow::WriterId platform_writer{}, supervisor_writer{}, phase_writer{};
  bool platform_gone = false;
  // The services this console has no DDS match with (but the platform: NO PLATFORM says it).
  std::string unseen;
  // Alarms about the writers themselves (a second writer, a counter gone back, an untrusted or
  // a new writer), counted, with the latest one's text.
  std::uint64_t writer_alarms = 0;
  std::string writer_alarm;
};

// A state topic the station believes from one writer: who follows whom, the role whose identity
// that writer must hold under --security, and the reader. The reader hands every sample over as
// it arrives (a listener): a reader taking at its own pace from a history of one would see only
// the newest of two interleaving writers, and might never see the second.
template <class T, class PubSubType>
struct Followed {
  using OnSample = typename bus::Reader<T, PubSubType>::OnSampleInfo;
  Followed(bus::Participant& p, const char* topic, const std::string& profile, const char* role_,
           const char* what_, OnSample on_sample)
      : role(role_), what(what_), reader(p, topic, profile, std::move(on_sample)) {}
  follow::SingleWriter follower{static_cast<std::int64_t>(kStaleS * 1e9)};
  const char* role;                   // the security role that owns the topic ("platform")
  const char* what;                   // for alarms ("PlatformState")
  std::string second;                 // the latest second writer alarm, for a refusal to confirm
  bus::Reader<T, PubSubType> reader;  // last: its callbacks use the members above
};

class InstructorLink {
 public:
  // `name`: the executable's, for its participant; `source`: what its commands say they are
  // (one command may say more, see motion()); `cancelled`: a Ctrl-C, stops a wait.
  InstructorLink(
      const cli::Args& args, const char* name, std::string source,
      std::function<bool()> cancelled = [] { return false; })
      : part_(service::participant_options(args, name)),
        targets_(part_, bus::topic::kParamTargets, "state", "supervisor", "ParamTargets",
                 [this](const msg::ParamTargets& t, const SampleInfo& i) {
                   arrive(targets_, t, i, [&] { view_.targets = t, view_.have_targets = true; });
                 }),
        status_(part_, bus::topic::kParamStatus, "state", "washout", "ParamStatus",
                [this](const msg::ParamStatus& t, const SampleInfo& i) {
                  arrive(status_, t, i, [&] {
                    view_.status = t, view_.have_status = true, view_.status_at = Clock::now();
                  });
                }),
        supervisor_(part_, bus::topic::kSupervisorStatus, "state", "supervisor", "SupervisorStatus",
                    [this](const msg::SupervisorStatus& t, const SampleInfo& i) {
                      arrive(supervisor_, t, i, [&] {
                        view_.supervisor = t, view_.have_supervisor = true;
                        view_.supervisor_at = Clock::now();
                        view_.supervisor_writer = supervisor_.follower.followed();
                      });
                    }),
        platform_(part_, bus::topic::kPlatformStatus, part_.stream_profile(), "platform",
                  "PlatformState",
                  [this](const msg::PlatformState& t, const SampleInfo& i) {
                    arrive(platform_, t, i, [&] {
                      view_.platform = t, view_.have_platform = true;
                      view_.platform_at = Clock::now();
                      view_.platform_writer = platform_.follower.followed();
                    });
                  }),
        phase_(part_, bus::topic::kFlightPhase, "state", "flight", "FlightPhase",
               [this](const msg::FlightPhase& t, const SampleInfo& i) {
                 arrive(phase_, t, i, [&] {
                   view_.phase = t, view_.have_phase = true, view_.phase_at = Clock::now();
                   view_.phase_writer = phase_.follower.followed();
                 });
               }),
        requests_(part_, bus::topic::kParamRequest, "command"),
        motion_(part_, bus::topic::kMotionCommand, "command"),
        flight_(part_, bus::topic::kFlightCommand, "command"),
        source_(std::move(source)),
        cancelled_(std::move(cancelled)) {
    // Ids unique across console runs: wall-clock microseconds.
    next_id_ =
        static_cast<unsigned long long>(std::chrono::duration_cast<std::chrono::microseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count());
  }
  ~InstructorLink() {  // no callback runs into a half-destroyed link
    targets_.reader.stop(), status_.reader.stop(), supervisor_.reader.stop();
    platform_.reader.stop(), phase_.reader.stop();
  }

  // What the samples do not say: the followed writers that left, and who cannot be seen.
  void poll() {
    std::lock_guard<std::mutex> lk(m_);
    lost(targets_), lost(status_), lost(supervisor_), lost(platform_), lost(phase_);
    view_.platform_gone = platform_.follower.following() &&
                          platform_.follower.silent(runtime::monotonic_ns()) &&
                          !platform_.reader.writer_matched(platform_.follower.followed());
    view_.unseen.clear();
    for (const auto& [who, matched] :
         {std::pair<const char*, int>{"flight", phase_.reader.matched()},
          {"washout", status_.reader.matched()},
          {"supervisor", supervisor_.reader.matched()}})
      if (matched == 0) view_.unseen += (view_.unseen.empty() ? "" : ", ") + std::string(who);
  }
  InstructorView view() {
    std::lock_guard<std::mutex> lk(m_);
    return view_;
  }
  // Polls until pred(view), the timeout, or a Ctrl-C (false for both).
  bool wait(const std::function<bool(const InstructorView&)>& pred,
            std::chrono::milliseconds timeout,
            std::chrono::milliseconds every = std::chrono::milliseconds(10)) {
    const auto end = Clock::now() + timeout;
    do {
      poll();
      if (pred(view())) return true;
      if (cancelled_()) return false;
      std::this_thread::sleep_for(every);
    } while (Clock::now() < end);
    return false;
  }
  // How long the last command's acknowledgement took from its first write, ms (polled every
  // ms), and how many times it was written.
  double last_ack_ms() const { return last_ack_ms_; }
  int last_writes() const { return last_writes_; }
  // Said when an answer is slow in coming (the interactive console shows it).
  void on_waiting(std::function<void(const std::string&)> f) { waiting_ = std::move(f); }

  // A parameter request, answered by the supervisor: 0 applied, 1 refused, 3 not confirmed, 4
  // cancelled.
  // Each command may name its sender beyond the link's source (`from`: a browser session); one
  // command at a time goes out (callers on several threads wait their turn).
  int request(msg::ParamRequest r, std::string* reason, const std::string& from = "") {
    return send_confirmed(
        requests_, r, supervisor_, "supervisor", reason, from,
        [](const InstructorView& v, const follow::WriterId& to, unsigned long long id) {
          return v.have_supervisor && v.supervisor_writer == to
                     ? answered(service::answer_of(v.supervisor.ack(), id))
                     : std::nullopt;
        });
  }
  // A flight command to the flight model (freeze, resume, scenario: a file on its computer or
  // a name in its configs/scenarios/).
  int flight(msg::FlightCommandKind kind, const std::string& scenario, std::string* reason,
             const std::string& from = "") {
    msg::FlightCommand c;
    c.kind(kind);
    c.scenario(scenario);
    return send_confirmed(
        flight_, c, phase_, "flight model", reason, from,
        [](const InstructorView& v, const follow::WriterId& to, unsigned long long id) {
          return v.have_phase && v.phase_writer == to
                     ? answered(service::answer_of(v.phase.ack(), id))
                     : std::nullopt;
        });
  }
  // A motion command to the platform directly: done only when the platform's own state shows
  // it carried it out.
  // An emergency stop does not wait its turn behind another command's confirmation (a station
  // serves several browsers): it goes out in a lane of its own, at once.
  int motion(msg::MotionCommandKind kind, std::string* reason, const std::string& from = "") {
    msg::MotionCommand c;
    c.kind(kind);
    return send_confirmed(
        motion_, c, platform_, "platform", reason, from,
        [kind](const InstructorView& v, const follow::WriterId& to, unsigned long long id) {
          if (!v.have_platform || v.platform_writer != to) return std::optional<Answer>();
          return answered(service::answer_of(v.platform.ack(), id), carried_out(kind, v.platform));
        },
        /*resend=*/true, /*urgent=*/kind == msg::MotionCommandKind::EMERGENCY_STOP);
  }
  const std::string& source() const { return source_; }
  // Its participant, for a station's own readers beside the link's.
  bus::Participant& participant() { return part_; }

 private:
  // An answer from the writer the command went to: accepted or refused (with the reason), and
  // whether the state shows the command carried out.
  struct Answer {
    bool accepted;
    bool carried_out;
    std::string reason;
  };
  // An Ack's answer (service::answer_of), carried out unless the state says otherwise.
  static std::optional<Answer> answered(const std::optional<service::AckAnswer>& a,
                                        bool carried_out = true) {
    if (!a) return std::nullopt;
    return Answer{a->accepted, carried_out, a->reason};
  }
  // What the platform's state must show for an accepted motion command to be done: an emergency
  // stop by its latch and a stopping mode, not by its id alone.
  static bool carried_out(msg::MotionCommandKind kind, const msg::PlatformState& p) {
    const auto mode = static_cast<platform::Mode>(p.mode());
    const bool moving = mode == platform::Mode::kEngaging || mode == platform::Mode::kEngaged;
    switch (kind) {
      case msg::MotionCommandKind::EMERGENCY_STOP:
        return p.emergency_stop() && !moving;
      case msg::MotionCommandKind::PARK:
        return !moving;
      case msg::MotionCommandKind::ENGAGE:
        return moving;
      case msg::MotionCommandKind::RESET_FAULT:
        return !p.emergency_stop() && mode != platform::Mode::kFault;
      default:
        return false;
    }
  }
  static std::string not_shown(const InstructorView& v) {
    return std::string("its state shows ") +
           platform::mode_name(static_cast<platform::Mode>(v.platform.mode())) +
           (v.platform.emergency_stop() ? " with the emergency stop latched"
                                        : " without an emergency stop latched");
  }

  // On the reader's thread, for each sample: stored (store()) if the follower believes it; what
  // the follower says of its writer raises an alarm.
  template <class T, class PST, class Store>
  void arrive(Followed<T, PST>& f, const T& sample, const SampleInfo& info, const Store& store) {
    std::lock_guard<std::mutex> lk(m_);
    const bool trusted = !part_.secure() || part_.sender_of(info) == f.role;
    if (follow::believed(f.follower.offer(bus::writer_of(info), counter_of(sample),
                                          runtime::monotonic_ns(), trusted)))
      store();
    for (const follow::Event& e : f.follower.take_events()) writer_alarm(f, e, info);
  }
  template <class T, class PST>
  void lost(Followed<T, PST>& f) {
    if (f.follower.following() && !f.reader.writer_matched(f.follower.followed()))
      f.follower.lost(f.follower.followed());
  }
  static std::uint64_t counter_of(const msg::PlatformState& p) { return p.tick(); }
  template <class T>
  static std::uint64_t counter_of(const T& t) {
    return t.header().seq();
  }
  template <class T, class PST>
  void writer_alarm(Followed<T, PST>& f, const follow::Event& e,
                    const eprosima::fastdds::dds::SampleInfo& info) {
    const std::string w =
        follow::writer_text(e.writer) +
        (part_.secure() ? " (" + text::quoted(part_.sender_of(info), 48) + ")" : std::string());
    const std::string what = f.what;
    switch (e.kind) {
      case follow::Event::kSecondWriter:
        view_.writer_alarm = "a second " + what + " writer " + w + " (not believed)";
        f.second = view_.writer_alarm;
        break;
      case follow::Event::kBackwards:
        view_.writer_alarm = what + " from " + w + " went back (refused)";
        break;
      case follow::Event::kUntrusted:
        view_.writer_alarm = what + " from " + w + ", not the " + f.role + " (refused)";
        break;
      case follow::Event::kSwitched:
        view_.writer_alarm = "a new " + what + " writer " + w + " (the one before fell silent)";
        break;
    }
    ++view_.writer_alarms;
  }

  // Sends `m` with a fresh id to the service whose state `f` follows, and waits up to 5 s for
  // that writer's answer: 0 accepted (and carried out), 1 refused (reason set), 3 not confirmed,
  // 4 cancelled by Ctrl-C (before the write: nothing was sent; after it: not waited for). It
  // writes only once that service's own reader of the command topic is matched (a write reaches
  // only the readers matched so far: another reader matched first would take it alone). With
  // `resend` (motion commands: the platform answers a repeat of a command it has carried out
  // without carrying it out again), it writes again every 200 ms until it sees the answer.
  template <class W, class M, class T, class PST, class Ack>
  int send_confirmed(W& w, M& m, Followed<T, PST>& state, const std::string& who,
                     std::string* reason, const std::string& from, const Ack& ack,
                     bool resend = false, bool urgent = false) {
    std::lock_guard<std::mutex> one_at_a_time(urgent ? urgent_m_ : send_m_);
    const follow::SingleWriter& f = state.follower;
    m.id(++next_id_);
    m.source(from.empty() ? source_ : (source_ + " " + from).substr(0, 200));
    follow::WriterId to{};
    if (!wait_target(w, f, who, &to)) {
      if (cancelled_()) return finish(reason, 4, "cancelled: nothing was sent");
      return finish(reason, 3, "no " + who + " to be seen (no DDS match in 10 s)");
    }
    const auto sent = Clock::now();
    const auto end = sent + std::chrono::seconds(5);
    const unsigned long long id = m.id();
    std::optional<Answer> answer;
    bool told = false;
    int writes = 0;
    // Done: the answer, and the state's writers known for kObserveNs with the followed one among
    // them. A second writer that writes beside it meanwhile may be the one followed (a spoofer
    // discovered before the service): then no answer confirms anything.
    // Answered: refused, or accepted and shown carried out.
    const auto settled = [&] { return answer && (!answer->accepted || answer->carried_out); };
    const auto done = [&](const InstructorView& v) {
      answer = ack(v, to, id);
      std::int64_t since = state.reader.last_match_change_ns();
      {
        std::lock_guard<std::mutex> lk(m_);
        since = std::max(since, f.followed_since());
      }
      return settled() && runtime::monotonic_ns() - since >= kObserveNs;
    };
    bool finished = false;
    do {
      // Written again only while its answer is not in (an answer waits out the window alone).
      if (writes == 0 || (resend && !settled())) w.write(m), ++writes;
      last_writes_ = writes;
      finished =
          wait(done, resend ? std::chrono::milliseconds(200) : std::chrono::milliseconds(500),
               std::chrono::milliseconds(1));
      if (!finished && !told && waiting_) {
        waiting_("  sent; waiting for the " + who + "'s answer (Ctrl-C stops waiting)\n");
        told = true;
      }
    } while (!finished && !cancelled_() && Clock::now() < end);
    if (!finished && cancelled_())
      return finish(reason, 4,
                    "cancelled: sent, but its answer was not waited for (it may be carried out)");
    if (!answer) return finish(reason, 3, "the " + who + " did not answer within 5 s");
    if (const std::string two = contested(state); !two.empty())
      return finish(reason, 3,
                    "the answer came, but " + two + ": which is the " + who + " cannot be told");
    if (!finished)
      return finish(
          reason, 3,
          "the " + who + " accepted it, but in 5 s " + not_shown(view()) + " (not carried out)");
    last_ack_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
    return finish(reason, answer->accepted ? 0 : 1, text::escaped(answer->reason, 200));
  }
  // Who writes the state beside the followed writer, if anyone does.
  template <class T, class PST>
  std::string contested(const Followed<T, PST>& state) {
    std::lock_guard<std::mutex> lk(m_);
    return state.follower.contested(runtime::monotonic_ns())
               ? "another writer writes its state beside " +
                     follow::writer_text(state.follower.followed()) + " (" + state.second + ")"
               : std::string();
  }
  // Up to 10 s for the service (the one writer of its state this console follows, live) and its
  // reader of the command topic: discovery with DDS Security (an authentication handshake
  // with each peer) on a busy computer took more than 5.
  template <class W>
  bool wait_target(W& w, const follow::SingleWriter& f, const std::string& who,
                   follow::WriterId* to) {
    const auto end = Clock::now() + std::chrono::seconds(10);
    bool told = false;
    while (true) {
      poll();
      {
        std::lock_guard<std::mutex> lk(m_);
        const std::int64_t now = runtime::monotonic_ns();
        if (!f.silent(now) && w.matched_participant(follow::participant_of(f.followed()))) {
          *to = f.followed();
          return true;
        }
      }
      if (Clock::now() > end || cancelled_()) return false;
      if (!told && waiting_ && Clock::now() > end - std::chrono::milliseconds(9500)) {
        waiting_("  looking for the " + who + " (Ctrl-C cancels: nothing sent)\n");
        told = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  static int finish(std::string* reason, int rc, const std::string& why) {
    *reason = why;
    return rc;
  }

  bus::Participant part_;
  std::mutex m_;  // the view and the followers: the readers' threads and the console's
  InstructorView view_;
  Followed<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_;
  Followed<msg::ParamStatus, msg::ParamStatusPubSubType> status_;
  Followed<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> supervisor_;
  Followed<msg::PlatformState, msg::PlatformStatePubSubType> platform_;
  Followed<msg::FlightPhase, msg::FlightPhasePubSubType> phase_;
  bus::Writer<msg::ParamRequest, msg::ParamRequestPubSubType> requests_;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion_;
  bus::Writer<msg::FlightCommand, msg::FlightCommandPubSubType> flight_;
  std::string source_;
  std::function<bool()> cancelled_;
  std::mutex send_m_;                           // one command at a time,
  std::mutex urgent_m_;                         // beside an emergency stop's lane
  std::atomic<unsigned long long> next_id_{0};  // commands' ids (an emergency stop's too)
  std::atomic<double> last_ack_ms_{0};
  std::atomic<int> last_writes_{0};
  std::function<void(const std::string&)> waiting_;
};

}  // namespace motioncue::service
