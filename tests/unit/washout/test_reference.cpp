// The shipped filter against the readable reference model (tests/support/reference_washout.*,
// the straightforward filter of 777cb57), value for value on every shipped set: a rich input in
// every axis, with a change of set mid-run (the cost order switching, P0 carried along).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"
#include "reference_washout.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 0.002;

WashoutInput input(double t) {
  WashoutInput in;
  in.f_AA = Vec3(2.0 * std::sin(1.1 * t) + (t > 3 && t < 4 ? 3.0 : 0.0),
                 1.2 * std::sin(2.3 * t + 0.4), -kGravity + 1.5 * std::sin(0.7 * t));
  in.w_AA = Vec3(0.2 * std::sin(1.7 * t), 0.1 * std::cos(0.9 * t), 0.15 * std::sin(0.5 * t));
  return in;
}

std::vector<std::string> shipped_sets() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(MOTIONCUE_CONFIG_DIR "/washout"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_same(const WashoutOutput& a, const WashoutOutput& b, const std::string& where) {
  const auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-12 * std::max(1.0, std::max(std::abs(x), std::abs(y)));
  };
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(close(a.S[i], b.S[i])) << where << " S" << i << " " << a.S[i] << " " << b.S[i];
    ASSERT_TRUE(close(a.beta[i], b.beta[i])) << where << " beta" << i;
    ASSERT_TRUE(close(a.f_p[i], b.f_p[i])) << where << " f_p" << i;
    ASSERT_TRUE(close(a.w_S[i], b.w_S[i])) << where << " w_S" << i;
  }
  for (std::size_t c = 0; c < kNumPairs; ++c)
    for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(close(a.P[c][i], b.P[c][i])) << where << " P";
}

TEST(ReferenceModel, TheFilterComputesWhatTheReadableModelComputesOnEveryShippedSet) {
  const std::vector<std::string> sets = shipped_sets();
  ASSERT_GE(sets.size(), 10u);
  const Vec3 head(0.2, -0.1, -0.8);
  for (std::size_t n = 0; n < sets.size(); ++n) {
    const WashoutParams p = config::load_param_set(sets[n], kDt).params;
    const WashoutParams q = config::load_param_set(sets[(n + 1) % sets.size()], kDt).params;
    WashoutFilter filter(p, head);
    reference::ReferenceWashout model(p, head);
    for (int k = 0; k < 5000; ++k) {
      if (k == 2500) {  // another set at once (the cost order too): both take it alike
        filter.set_params(q);
        model.set_params(q);
      }
      const WashoutInput in = input(k * kDt);
      ASSERT_EQ(filter.step(in, kDt), model.step(in, kDt));
      expect_same(
          filter.output(), model.output(),
          std::filesystem::path(sets[n]).filename().string() + " step " + std::to_string(k));
    }
  }
}

}  // namespace
}  // namespace motioncue::washout
