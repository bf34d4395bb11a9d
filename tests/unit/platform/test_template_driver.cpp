// The template driver under MotionBase, writing into a byte sink held here: the start string on
// engage, frames at their rate that parse back to the setpoints within the quantisation, the
// stop string once parked and nothing after it, values never outside their range (the pose's
// axes too), and a sink that refuses the frames faulting the base, which still ends stopped.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "base_rig.hpp"
#include "motioncue/platform/template_driver.hpp"

namespace motioncue::platform {
namespace {

using testing::kServoDt;

struct Sink final : ByteSink {
  bool write(const std::uint8_t* d, std::size_t n) override {
    if (refuse) return false;
    writes.emplace_back(d, d + n);
    return true;
  }
  std::vector<std::vector<std::uint8_t>> writes;
  bool refuse = false;
};

FieldFormat lengths_format(const Geometry& g) {
  FieldFormat f;
  f.bits = 16;
  f.lo = g.min_length;
  f.hi = g.max_length;
  return f;
}

struct TemplateRig {
  explicit TemplateRig(TemplateDriverOptions o = {})
      : g(testing::default_geometry()),
        frame("<255><255><A1><A2><A3><A4><A5><A6>", lengths_format(g)),
        driver(g, sink, FrameTemplate("S1!", {}), frame, FrameTemplate("S0!", {}), o),
        base(g, driver) {}
  void run(double seconds) {
    for (int k = 0; k < seconds / kServoDt; ++k) {
      t += kServoDt;
      if (k % 2 == 0) {  // a gentle heave, as the actuator block would send it
        Pose p;
        p.S.z() = 0.03 * std::sin(2 * t);
        base.command({inverse_kinematics(g, p), t, false, 1});
      }
      base.step(kServoDt);
    }
  }
  Geometry g;
  Sink sink;
  FrameTemplate frame;
  TemplateDriver driver;
  MotionBase base;
  double t = 0;
};

std::string text(const std::vector<std::uint8_t>& b) {
  return {b.begin(), b.end()};
}

TEST(TemplateDriver, StartsOnEngageSendsFramesAtItsRateAndStopsOnceParked) {
  TemplateRig r;
  r.run(0.5);
  EXPECT_TRUE(r.sink.writes.empty()) << "nothing before the engage";
  ASSERT_TRUE(r.base.engage());
  r.run(0.001);
  ASSERT_FALSE(r.sink.writes.empty());
  EXPECT_EQ(text(r.sink.writes.front()), "S1!");
  r.run(10);
  ASSERT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  const std::size_t frames = r.sink.writes.size() - 1;
  EXPECT_NEAR(static_cast<double>(frames), 100 * 10.001, 2) << "100 frames a second";
  // Each frame parses back to the setpoint written about then, within the quantisation.
  std::array<double, 6> v{};
  std::size_t used = 0;
  const auto& last = r.sink.writes.back();
  ASSERT_TRUE(r.frame.parse(last.data(), last.size(), v, used));
  const double q = (r.g.max_length - r.g.min_length) / 65535;
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(v[i], r.base.status().setpoint[i], q + 0.5 * 0.01 * 0.06)
        << "within the quantisation and half a frame of the heave's motion";
  ASSERT_TRUE(r.base.park());
  r.run(15);
  ASSERT_EQ(r.base.status().mode, Mode::kParked);
  EXPECT_EQ(text(r.sink.writes.back()), "S0!") << "the stop string, last";
  const auto& before_stop = r.sink.writes[r.sink.writes.size() - 2];
  ASSERT_TRUE(r.frame.parse(before_stop.data(), before_stop.size(), v, used));
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(v[i], park_lengths(r.g)[i], q) << "the last frame at the park lengths";
  const std::size_t n = r.sink.writes.size();
  r.run(1);
  EXPECT_EQ(r.sink.writes.size(), n) << "nothing after the stop string";
  EXPECT_EQ(r.driver.clamped(), 0u);
}

TEST(TemplateDriver, PoseAxesAreMappedOntoTheFieldsRangeAndNeverBeyondIt) {
  TemplateDriverOptions o;
  o.pose = true;
  o.pose_range = {{{-0.1, 0.1}, {-0.1, 0.1}, {-0.1, 0.1}, {-0.2, 0.2}, {-0.2, 0.2}, {-0.2, 0.2}}};
  TemplateRig r(o);
  Pose p;
  p.S.x() = 0.05;
  p.beta.y() = -0.3;  // beyond its range
  const auto v = r.driver.values_of(inverse_kinematics(r.g, p));
  const FieldFormat f = lengths_format(r.g);
  EXPECT_NEAR(v[0], f.lo + 0.75 * (f.hi - f.lo), 1e-6) << "surge 0.05 in [-0.1, 0.1]";
  EXPECT_NEAR(v[2], f.lo + 0.5 * (f.hi - f.lo), 1e-6) << "heave 0: the middle";
  EXPECT_DOUBLE_EQ(v[4], f.lo) << "pitch -0.3 written at its range's end";
  EXPECT_EQ(r.driver.clamped(), 1u);
}

TEST(TemplateDriver, ASinkThatRefusesTheFramesFaultsTheBaseWhichStillEndsStopped) {
  TemplateRig r;
  ASSERT_TRUE(r.base.engage());
  r.run(6);
  ASSERT_EQ(r.base.status().mode, Mode::kEngaged);
  r.sink.refuse = true;
  r.run(0.2);
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "controller output refuses its frames (10 writes in a row)");
  r.sink.refuse = false;  // it comes back while the base settles
  r.run(15);
  EXPECT_EQ(text(r.sink.writes.back()), "S0!") << "stopped once the settle ended";
  EXPECT_FALSE(r.driver.started());
  std::string why;
  ASSERT_TRUE(r.base.reset_fault(&why)) << why;
  EXPECT_TRUE(r.base.engage(&why)) << why << ": the output is tried afresh after a reset";
}

TEST(TemplateDriver, StartAndStopTakeNoFieldsAndTheFrameNeedsOne) {
  const Geometry g = testing::default_geometry();
  Sink s;
  const FrameTemplate plain("X", {}), fielded("<A1>", lengths_format(g));
  EXPECT_THROW(TemplateDriver(g, s, fielded, fielded, plain, {}), std::invalid_argument);
  EXPECT_THROW(TemplateDriver(g, s, plain, plain, plain, {}), std::invalid_argument);
  EXPECT_NO_THROW(TemplateDriver(g, s, plain, fielded, plain, {}));
}

}  // namespace
}  // namespace motioncue::platform
