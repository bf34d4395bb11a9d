#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <thread>

#include "motioncue/service/match_watch.hpp"

namespace motioncue::service {
namespace {

bool until(const std::function<bool()>& pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!pred())
    if (std::chrono::steady_clock::now() > end)
      return false;
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return true;
}

// A peer missing past the patience is reported, again after `repeat`, and once more when it is
// seen; one that was there all along is never mentioned.
TEST(MatchWatch, SaysWhatItCannotSeeUntilItSeesIt) {
  std::atomic<int> missing{0}, present{1};
  ::testing::internal::CaptureStdout();
  {
    MatchWatch w("svc",
                 {{"the washout", "washout", [&] { return missing.load(); }},
                  {"the platform", "platform", [&] { return present.load(); }}},
                 std::chrono::milliseconds(300), std::chrono::milliseconds(600));
    EXPECT_TRUE(until([&] { return w.missing() == 1u; })) << "not reported missing";
    EXPECT_EQ(w.peers(w.missing()), "washout");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // said again after 0.6 s
    missing = 1;
    EXPECT_TRUE(until([&] { return w.missing() == 0u; }))  // said "sees again" before clearing
        << "still reported missing";
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("svc: cannot see the washout (no DDS match for"), std::string::npos) << out;
  const auto first = out.find("cannot see the washout");
  EXPECT_NE(out.find("cannot see the washout", first + 1), std::string::npos)
      << "said once, not kept saying: " << out;
  EXPECT_NE(out.find("svc: sees the washout again"), std::string::npos) << out;
  EXPECT_EQ(out.find("the platform"), std::string::npos) << out;
}

}  // namespace
}  // namespace motioncue::service

namespace motioncue::service {
namespace {

TEST(MatchWatch, NamesEachMissingPeerOnce) {
  MatchWatch w("svc", {{"a", "flight", [] { return 1; }},
                       {"b", "actuators", [] { return 1; }},
                       {"c", "actuators", [] { return 1; }}});
  EXPECT_EQ(w.peers(0), "");
  EXPECT_EQ(w.peers(0b110), "actuators");
  EXPECT_EQ(w.peers(0b111), "flight, actuators");
}

}  // namespace
}  // namespace motioncue::service
