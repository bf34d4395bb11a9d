#include <gtest/gtest.h>

#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/convert.hpp"

namespace motioncue::service {
namespace {

TEST(Text, RoundTripsCutsToFitAndZeroFills) {
  std::array<char, 8> a{};
  a.fill('x');
  set_text(a, "abc");
  EXPECT_EQ(text_of(a), "abc");
  for (std::size_t i = 3; i < a.size(); ++i) EXPECT_EQ(a[i], '\0') << i;
  set_text(a, "0123456789");  // cut to 7 bytes and the NUL
  EXPECT_EQ(text_of(a), "0123456");
  EXPECT_EQ(a.back(), '\0');
  set_text(a, "");
  EXPECT_EQ(text_of(a), "");
  a.fill('y');  // no NUL at all (a foreign writer): all of it, never past the end
  EXPECT_EQ(text_of(a), "yyyyyyyy");
}

// A pose the washout flags (its filter was reset) reaches the actuator block as a non-finite
// pose, which the limiter holds off and flags in turn; the platform takes the flag and the
// command's sample time with the lengths.
TEST(Convert, AFaultedPoseIsHeldOffAndTheFlagReachesTheBase) {
  msg::PlatformPose p;
  p.position({0.01, 0.02, 0.03});
  EXPECT_TRUE(pose_of(p).S.allFinite());
  p.fault(true);
  EXPECT_FALSE(pose_of(p).S.allFinite());
  EXPECT_FALSE(pose_of(p).beta.allFinite());

  msg::ActuatorCommand c;
  c.length({1, 2, 3, 4, 5, 6});
  c.header().sample_time_s(12.5);
  c.fault(true);
  const platform::BaseCommand b = base_command_of(c);
  EXPECT_EQ(b.length, c.length());
  EXPECT_EQ(b.sample_time, 12.5);
  EXPECT_TRUE(b.fault);
}

// The platform state carries the base's fault and refusal reasons in 64-byte arrays: every
// reason the base gives fits whole.
TEST(Text, EveryMotionBaseReasonFitsThePlatformState) {
  const platform::Geometry g =
      config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
  platform::SimulatedDriver driver(g, platform::park_lengths(g));
  platform::MotionBase base(g, driver);
  msg::PlatformState st;
  std::vector<std::string> reasons;
  auto keep = [&](bool ok, const std::string& why) {
    if (!ok) reasons.push_back(why);
  };
  std::string why;
  keep(base.park(&why), why);
  keep(base.reset_fault(&why), why);
  ASSERT_TRUE(base.engage());
  keep(base.engage(&why), why);
  for (int i = 0; i < 20000 && base.status().mode != platform::Mode::kEngaged; ++i) base.step(1e-3);
  base.command({g.neutral, 0.0});  // one command, then silence: it faults
  for (int i = 0; i < 1000 && base.status().mode != platform::Mode::kFault; ++i) base.step(1e-3);
  ASSERT_EQ(base.status().mode, platform::Mode::kFault);
  reasons.push_back(base.status().fault);
  keep(base.reset_fault(&why), why);  // still settling
  keep(base.engage(&why), why);
  ASSERT_GE(reasons.size(), 5u);
  for (const auto& r : reasons) {
    ASSERT_FALSE(r.empty());
    answer(st.ack(), 7, false, r);
    const auto a = answer_of(st.ack(), 7);
    ASSERT_TRUE(a.has_value());
    EXPECT_FALSE(a->accepted);
    EXPECT_EQ(a->reason, r);
    set_text(st.fault(), r);
    EXPECT_EQ(text_of(st.fault()), r);
  }
}

// The one acknowledgement convention: an Ack answers only the command whose id it shows; an
// accepted command carries no reason; a long reason is cut to fit, never past the array.
TEST(Convert, AnAckAnswersItsOwnCommandOnly) {
  msg::Ack ack;
  EXPECT_FALSE(answer_of(ack, 1).has_value()) << "no answer yet";
  answer(ack, 1, false, "the local stop input is active");
  EXPECT_FALSE(answer_of(ack, 2).has_value());
  ASSERT_TRUE(answer_of(ack, 1).has_value());
  EXPECT_EQ(answer_of(ack, 1)->reason, "the local stop input is active");
  answer(ack, 2, true, "ignored when accepted");
  EXPECT_FALSE(answer_of(ack, 1).has_value());
  EXPECT_TRUE(answer_of(ack, 2)->accepted);
  EXPECT_EQ(answer_of(ack, 2)->reason, "");
  answer(ack, 3, false, std::string(10'000, 'r'));
  EXPECT_EQ(answer_of(ack, 3)->reason, std::string(ack.reason().size() - 1, 'r'));
}

// The cost order on the wire: each of the washout's there and back; a number the IDL does not
// name (a foreign writer) is refused with a reason, and nothing is written.
TEST(Convert, TheCostOrderGoesOnTheWireAndBackAndAnUnknownOneIsRefused) {
  for (const auto o : {washout::CostOrder::kTwo, washout::CostOrder::kFour,
                       washout::CostOrder::kSix, washout::CostOrder::kPiecewiseLinear})
    EXPECT_EQ(cost_order_of(wire_cost_order(o)), o);
  const auto foreign = static_cast<msg::CostOrder>(9);
  EXPECT_FALSE(cost_order_of(foreign).has_value());
  washout::WashoutParams p;
  p.cost_order = washout::CostOrder::kSix;
  std::string why;
  EXPECT_FALSE(params_from({}, foreign, p, &why));
  EXPECT_EQ(why, "cost order 9 is not one of the IDL's (2, 4, 6 or PL)");
  EXPECT_EQ(p.cost_order, washout::CostOrder::kSix) << "nothing written";
}

}  // namespace
}  // namespace motioncue::service
