#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "motioncue/service/match_watch.hpp"

namespace motioncue::service {
namespace {

// A peer missing past the patience is reported, again after `repeat`, and once more when it is
// seen; one that was there all along is never mentioned.
TEST(MatchWatch, SaysWhatItCannotSeeUntilItSeesIt) {
  std::atomic<int> missing{0}, present{1};
  ::testing::internal::CaptureStdout();
  {
    MatchWatch w("svc",
                 {{"the washout", [&] { return missing.load(); }},
                  {"the platform", [&] { return present.load(); }}},
                 std::chrono::milliseconds(300), std::chrono::milliseconds(600));
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));  // reported at ~0.5 and ~1.25 s
    missing = 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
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
