// The template driver: a hobby motion controller (an Arduino, ODrive or AASD servo controller
// fed SimTools/FlyPT-style "interface output") sent a frame rendered from a FrameTemplate at a
// stated rate, through a byte sink (a serial port or UDP in the platform service). Plain C++:
// no I/O here, time comes in as dt.
//
// The start string is sent on engage; the frames then follow, each from the mean of the
// setpoints since the previous one (a boxcar: no aliasing of the servo's reference onto the
// frame rate); the stop string is sent once the base is parked again (after a park, a fault's
// settle, or the exit's park), and no frame after it. Values are the six actuator lengths, or
// the pose's six axes (surge, sway, heave in m, roll, pitch, yaw in rad, by forward kinematics),
// each in its configured range and never written outside it. The controller gives no feedback:
// the feedback is the setpoint written (commanded, not measured). A sink that refuses kFailLimit
// writes in a row (a device unplugged) makes the feedback unhealthy: the base faults.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "motioncue/platform/frame_template.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/motion_base.hpp"

namespace motioncue::platform {

// Where the bytes go; write() never blocks: false when they were not all taken.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual bool write(const std::uint8_t* data, std::size_t size) = 0;
};

struct TemplateDriverOptions {
  double rate_hz = 100;  // frames per second
  bool pose = false;     // the fields are the pose's axes, not the actuator lengths
  // With pose: each axis's range (m, rad), mapped onto the field format's range.
  std::array<std::pair<double, double>, 6> pose_range{};
};

class TemplateDriver final : public ActuatorDriver {
 public:
  static constexpr int kFailLimit = 10;
  // start and stop have no fields (their literal bytes are sent); frame has at least one.
  TemplateDriver(const Geometry& g, ByteSink& sink, const FrameTemplate& start,
                 const FrameTemplate& frame, const FrameTemplate& stop,
                 const TemplateDriverOptions& o);

  void write(const Lengths& setpoint, double dt) override;
  const DriverFeedback& read() const override { return fb_; }
  void engage() override;
  void parked() override;
  void reset() override;  // a fault reset: the output is tried afresh
  // The process ends: the stop string, if the controller was started.
  void finish() { parked(); }

  bool started() const { return started_; }
  // The six values a frame is rendered from, for a mean setpoint (lengths, or the pose's axes
  // in the format's range).
  std::array<double, 6> values_of(const Lengths& mean);
  struct Counts {
    unsigned long long frames = 0, failed_writes = 0, starts = 0, stops = 0;
    unsigned long long unrendered = 0;  // frames not written: a value not finite
  };
  const Counts& counts() const { return counts_; }
  unsigned long long clamped() const { return frame_.clamped() + pose_clamped_; }

 private:
  void send(const std::vector<std::uint8_t>& bytes);

  const Geometry& g_;
  ByteSink& sink_;
  std::vector<std::uint8_t> start_, stop_;
  FrameTemplate frame_;
  TemplateDriverOptions opt_;
  ForwardKinematics fk_;
  DriverFeedback fb_;
  bool started_ = false;
  int fails_in_row_ = 0;
  double now_ = 0, next_send_ = 0;
  Lengths sum_{};
  int summed_ = 0;
  std::vector<std::uint8_t> buf_;
  unsigned long long pose_clamped_ = 0;
  Counts counts_;
};

}  // namespace motioncue::platform
