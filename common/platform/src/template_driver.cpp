#include "motioncue/platform/template_driver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motioncue::platform {

TemplateDriver::TemplateDriver(const Geometry& g, ByteSink& sink, const FrameTemplate& start,
                               const FrameTemplate& frame, const FrameTemplate& stop,
                               const TemplateDriverOptions& o)
    : g_(g),
      sink_(sink),
      start_(start.literal()),
      stop_(stop.literal()),
      frame_(frame),
      opt_(o),
      fk_(g) {
  if (start.fields() != 0 || stop.fields() != 0)
    throw std::invalid_argument("the start and stop strings take no fields (<A1>..<A6>)");
  if (frame.fields() == 0) throw std::invalid_argument("the frame has no field (<A1>..<A6>)");
  if (!(o.rate_hz > 0)) throw std::invalid_argument("the frame rate must be > 0");
  for (const auto& [lo, hi] : o.pose_range)
    if (o.pose && !(lo < hi)) throw std::invalid_argument("a pose axis range needs lo < hi");
  fb_.length = park_lengths(g);
  buf_.reserve(256);
}

std::array<double, 6> TemplateDriver::values_of(const Lengths& mean) {
  std::array<double, 6> v{};
  if (!opt_.pose) {
    std::copy(mean.begin(), mean.end(), v.begin());
    return v;
  }
  const Pose p = fk_.solve(mean).pose;  // the previous pose kept if it did not converge
  const std::array<double, 6> axes{p.S.x(), p.S.y(), p.S.z(), p.beta.x(), p.beta.y(), p.beta.z()};
  const FieldFormat& f = frame_.format();
  for (std::size_t i = 0; i < 6; ++i) {  // each axis's range onto the field's
    const auto [lo, hi] = opt_.pose_range[i];
    const double u = (axes[i] - lo) / (hi - lo);
    if (u < 0 || u > 1) ++pose_clamped_;
    v[i] = f.lo + (f.hi - f.lo) * std::clamp(u, 0.0, 1.0);
  }
  return v;
}

void TemplateDriver::write(const Lengths& setpoint, double dt) {
  if (!(dt > 0 && dt < 1)) return;
  now_ += dt;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    fb_.velocity[i] = (setpoint[i] - fb_.length[i]) / dt;  // commanded, not measured
    fb_.length[i] = setpoint[i];
  }
  if (!started_) return;
  for (std::size_t i = 0; i < kNumActuators; ++i) sum_[i] += setpoint[i];
  ++summed_;
  if (now_ < next_send_) return;
  next_send_ += 1.0 / opt_.rate_hz;
  if (next_send_ <= now_) next_send_ = now_ + 1.0 / opt_.rate_hz;
  Lengths mean;
  for (std::size_t i = 0; i < kNumActuators; ++i) mean[i] = sum_[i] / summed_;
  sum_ = {};
  summed_ = 0;
  if (!frame_.render(values_of(mean), buf_)) {
    ++counts_.unrendered;  // nothing written for a value that is not finite
    return;
  }
  ++counts_.frames;
  send(buf_);
}

void TemplateDriver::send(const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) return;
  if (sink_.write(bytes.data(), bytes.size())) {
    fails_in_row_ = 0;
    return;
  }
  ++counts_.failed_writes;
  if (++fails_in_row_ >= kFailLimit && fb_.healthy) {
    fb_.healthy = false;
    fb_.fault =
        "controller output refuses its frames (" + std::to_string(kFailLimit) + " writes in a row)";
  }
}

void TemplateDriver::engage() {
  if (started_) return;
  started_ = true;
  ++counts_.starts;
  next_send_ = now_;  // the first frame at once
  sum_ = {};
  summed_ = 0;
  send(start_);
}

void TemplateDriver::reset() {
  fails_in_row_ = 0;
  fb_.healthy = true;
  fb_.fault.clear();
}

void TemplateDriver::parked() {
  if (!started_) return;
  started_ = false;
  ++counts_.stops;
  send(stop_);
}

}  // namespace motioncue::platform
