#include "motioncue/service/flight_outputs.hpp"

#include <algorithm>
#include <cstdio>

#include "motioncue/runtime/runtime.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/text/quote.hpp"

namespace motioncue::service {

namespace {
constexpr std::size_t kReasonBytes = 200;  // of a refusal's reason, on the wire and in the log
}

FlightOutputs::FlightOutputs(bus::Participant& part, const char* name)
    : name_(name),
      motion_out_(part, bus::topic::kAircraftMotion, part.stream_profile()),
      phase_out_(part, bus::topic::kFlightPhase, "state") {
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  seen_ = std::make_unique<MatchWatch>(
      name, std::vector<MatchWatch::Need>{{"aircraft-motion readers (motioncue-washout)", "washout",
                                           [this] { return motion_out_.matched(); }}});
}

void FlightOutputs::motion(double sample_time, const offline::AircraftSample& cues,
                           const Info& info, std::uint64_t epoch, std::int64_t now) {
  m_.header().seq(m_.header().seq() + 1);
  m_.header().sample_time_s(sample_time);
  m_.header().origin_stamp_ns(now);
  m_.header().stamp_ns(now);
  m_.header().epoch(epoch);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    m_.specific_force()[i] = cues.f[e];
    m_.body_rate()[i] = cues.w[e];
    m_.attitude()[i] = info.attitude[e];
  }
  m_.airspeed_mps(info.airspeed);
  m_.altitude_m(info.altitude);
  m_.source_time_s(info.source_time);
  motion_out_.write(m_);
  longest_write_ns_ = std::max(longest_write_ns_, runtime::monotonic_ns() - now);
}

void FlightOutputs::phase(const offline::AircraftSample& cues, const Phase& p, std::int64_t now,
                          bool due) {
  const std::uint32_t unseen = seen_->missing();
  if (!(first_ || due || unseen != was_unseen_ || cues.on_ground != phase_.on_ground() ||
        cues.touchdown != phase_.touchdown() || cues.turbulence != phase_.turbulence_level() ||
        p.frozen != phase_.frozen() || p.scenario != phase_.scenario() || now >= next_phase_ns_))
    return;
  next_phase_ns_ = now + 500'000'000;
  phase_.header() = m_.header();
  phase_.on_ground(cues.on_ground);
  phase_.touchdown(cues.touchdown);
  phase_.turbulence_level(cues.turbulence);
  phase_.frozen(p.frozen);
  phase_.scenario(p.scenario);
  phase_.scenario_left_s(p.left_s);
  if (unseen != was_unseen_) phase_.unseen(seen_->peers(unseen));
  was_unseen_ = unseen;
  const std::int64_t before = runtime::monotonic_ns();
  phase_out_.write(phase_);
  longest_write_ns_ = std::max(longest_write_ns_, runtime::monotonic_ns() - before);
  first_ = false;
}

void FlightOutputs::answer(unsigned long long id, bool ok, const std::string& why) {
  const std::string reason = text::escaped(why, kReasonBytes);  // bounded on the wire too
  service::answer(phase_.ack(), id, ok, reason);
  if (!ok) std::printf("%s: command %llu refused: %s\n", name_, id, reason.c_str());
  std::fflush(stdout);
}

}  // namespace motioncue::service
