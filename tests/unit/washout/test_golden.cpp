// Every result of the washout filter, bit for bit, over long demanding runs of every shipped
// set, with live switches between sets (G = 0 to G != 0 and back), inputs beyond the limits,
// refused inputs and three step sizes. The fingerprints were taken from the straightforward
// implementation (commit 777cb57, before issue 14's restructuring for speed); a change of one
// of them is a change of the filter's results and needs a reason, not a new number.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "config_files.hpp"
#include "fingerprint.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

const std::vector<std::string>& golden_sets() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v = test::all_configurations();
    v.push_back("GROUND");
    v.push_back("TURBULENCE");
    return v;
  }();
  return names;
}

WashoutParams load(const std::string& name) {
  return config::load_param_set(test::washout_config(name)).params;
}

void add_state(test::Fingerprint& fp, const WashoutFilter& f) {
  const WashoutOutput& o = f.output();
  for (const Vec3* v : {&o.S, &o.S_dot, &o.S_ddot, &o.beta, &o.beta_dot, &o.w_S, &o.w_S_dot, &o.f_p,
                        &o.a_c, &o.beta_c_dot, &o.J})
    fp.add_all(*v);
  for (const auto& p : o.P) fp.add_all(p);
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const ChannelState& s = f.channel(static_cast<Pair>(c));
    for (const double v : {s.xi, s.S, s.Sd, s.Sdd, s.bH, s.bHd, s.chi, s.bL, s.bLd, s.bT, s.bTd,
                           s.eta, s.etad, s.zeta, s.J})
      fp.add(v);
    fp.add_all(s.sig);
    fp.add_all(s.sigd);
    fp.add_all(s.sigdd);
    fp.add_all(s.d);
    fp.add_all(s.P);
    fp.add_all(s.dJdP);
  }
}

// 24 s of sines, held random steps and spikes on all six axes, beyond the sets' limits at
// times; a NaN every 997th pass (refused); dt 2 ms, then 1 ms, then 4 ms.
std::uint64_t run(const std::vector<WashoutParams>& schedule) {
  test::Xorshift rng(0x5eed);
  WashoutFilter f(schedule[0], Vec3(0.2, -0.1, -0.9));
  test::Fingerprint fp;
  Vec3 held_f = Vec3::Zero(), held_w = Vec3::Zero();
  double t = 0;
  const int n = 12000, per_set = n / static_cast<int>(schedule.size());
  for (int k = 0; k < n; ++k) {
    if (k > 0 && k % per_set == 0) f.set_params(schedule[static_cast<std::size_t>(k / per_set)]);
    const double dt = k < 6000 ? 0.002 : (k < 9000 ? 0.001 : 0.004);
    t += dt;
    if (k % 250 == 0)
      for (int a = 0; a < 3; ++a) {
        held_f[a] = rng.uniform(-4, 4);
        held_w[a] = rng.uniform(-0.3, 0.3);
      }
    WashoutInput in;
    in.f_AA = Vec3(0, 0, -kGravity) + held_f +
              Vec3(3 * std::sin(0.9 * t), 2.5 * std::sin(1.7 * t + 1), 2 * std::sin(3.1 * t));
    in.w_AA = held_w + Vec3(0.4 * std::sin(1.3 * t), 0.35 * std::sin(0.6 * t + 2),
                            0.3 * std::sin(2.3 * t + 0.5));
    if (k % 1500 == 700) in.f_AA[0] += 30;  // a spike beyond every f_limit
    if (k % 997 == 996) in.w_AA[1] = std::numeric_limits<double>::quiet_NaN();
    fp.add(f.step(in, dt) ? 1 : 0);
    add_state(fp, f);
  }
  EXPECT_EQ(f.rejected_steps(), 12u);  // the NaNs, nothing else
  EXPECT_EQ(f.resets(), 0u);           // the runs are demanding, not divergent
  fp.add(static_cast<double>(f.rejected_steps()));
  fp.add(static_cast<double>(f.resets()));
  return fp.value();
}

struct Golden {
  const char* name;
  std::uint64_t hash;
};

// Each set alone, then switched live to the set after it and to the fifth after it.
const Golden kAlone[] = {
    {"CW", 0x03fa42dcb33e36b5ULL},         {"AW2G", 0xd377e548e8cd0a14ULL},
    {"AW2F", 0x1c6228e078d78c39ULL},       {"AW2GF", 0xa4ff358c2c489a73ULL},
    {"AW4G", 0x782c9e530f86efdcULL},       {"AW4F", 0x54c761c1f535c07aULL},
    {"AW4GF", 0x69216ef1017b15afULL},      {"AW6G", 0xc9c0cd4ec31de3fbULL},
    {"AW6F", 0x7b3e70687917ab32ULL},       {"AW6GF", 0xa91ef6b2cc59f92dULL},
    {"AWPLG", 0x006532cf7f5ba30aULL},      {"AWPLF", 0x67dcd3e5ff393d0cULL},
    {"AWPLGF", 0xd40d4b092a690576ULL},     {"GROUND", 0xd99342b4d5e9b2e3ULL},
    {"TURBULENCE", 0x74905cd082e9db68ULL},
};
const Golden kSwitched[] = {
    {"CW", 0x700fec58c57bc345ULL},         {"AW2G", 0xc7deb56836ade950ULL},
    {"AW2F", 0x4b6c0081cb4c1258ULL},       {"AW2GF", 0x4045d1c4f12bf28aULL},
    {"AW4G", 0x317542b60a04f31cULL},       {"AW4F", 0x7d0411acfaf0c701ULL},
    {"AW4GF", 0x559e301690b5f705ULL},      {"AW6G", 0x322a688c5b683defULL},
    {"AW6F", 0xda7324902c9638d3ULL},       {"AW6GF", 0xd1734bdfd9233483ULL},
    {"AWPLG", 0x6ac5b058a5869ea0ULL},      {"AWPLF", 0x27ad44787c9b3560ULL},
    {"AWPLGF", 0x35e0b90b2086552bULL},     {"GROUND", 0x47647828135bf611ULL},
    {"TURBULENCE", 0x120fa02224ba16f9ULL},
};

TEST(Golden, EverySetAloneBitForBit) {
  for (const Golden& g : kAlone) {
    const std::uint64_t h = run({load(g.name)});
    EXPECT_EQ(h, g.hash) << g.name << std::hex << " 0x" << h;
  }
}

TEST(Golden, LiveSwitchesBitForBit) {
  const auto& names = golden_sets();
  ASSERT_EQ(names.size(), std::size(kSwitched));
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(names[i], kSwitched[i].name);
    const std::uint64_t h = run(
        {load(names[i]), load(names[(i + 1) % names.size()]), load(names[(i + 5) % names.size()])});
    EXPECT_EQ(h, kSwitched[i].hash) << names[i] << std::hex << " 0x" << h;
  }
}

// The smooth tilt limit (rate and acceleration) on a classical and an adaptive set.
TEST(Golden, TiltAccelerationLimitBitForBit) {
  const std::uint64_t expected[] = {0xb199c4428e02eb9dULL, 0x1c4c720a1ea58a7cULL};
  const char* sets[] = {"CW", "AW4G"};
  for (int i = 0; i < 2; ++i) {
    WashoutParams p = load(sets[i]);
    for (auto& c : p.ch) c.tilt_accel_limit = 20 * kDegToRad;
    const std::uint64_t h = run({p});
    EXPECT_EQ(h, expected[i]) << sets[i] << std::hex << " 0x" << h;
  }
}

}  // namespace
}  // namespace motioncue::washout
