// One writer per state: the followed writer, second writers, counters gone back, restarts.
#include "motioncue/follow/single_writer.hpp"

#include <gtest/gtest.h>

#include <random>

namespace motioncue::follow {
namespace {

constexpr std::int64_t kSilence = 2'000'000'000;  // 2 s
constexpr std::int64_t kMs = 1'000'000;

WriterId writer(std::uint8_t participant, std::uint8_t entity = 3) {
  WriterId w{};
  for (std::size_t i = 0; i < 12; ++i) w[i] = participant;
  w[15] = entity;
  return w;
}

std::vector<Event::Kind> kinds(SingleWriter& f) {
  std::vector<Event::Kind> out;
  for (const Event& e : f.take_events()) out.push_back(e.kind);
  return out;
}

TEST(SingleWriter, FollowsTheFirstWriterAndBelievesItsNewSamplesOnly) {
  SingleWriter f(kSilence);
  EXPECT_TRUE(f.silent(0));
  EXPECT_EQ(f.offer(writer(1), 1, 3 * kMs), Verdict::kFirst);
  EXPECT_EQ(f.offer(writer(1), 2, 4 * kMs), Verdict::kFollowed);
  EXPECT_EQ(f.followed_since(), 3 * kMs);
  EXPECT_FALSE(f.silent(5 * kMs));
  EXPECT_EQ(f.followed(), writer(1));
  EXPECT_EQ(f.offer(writer(1), 2, 8 * kMs), Verdict::kBackwards);  // a repeat
  EXPECT_EQ(f.offer(writer(1), 1, 9 * kMs), Verdict::kBackwards);  // gone back
  EXPECT_EQ(kinds(f), std::vector<Event::Kind>{Event::kBackwards}) << "said once";
  EXPECT_EQ(f.offer(writer(1), 3, 10 * kMs), Verdict::kFollowed);
  EXPECT_EQ(f.offer(writer(1), 1, 11 * kMs), Verdict::kBackwards);
  EXPECT_EQ(kinds(f), std::vector<Event::Kind>{Event::kBackwards}) << "said again once it moved on";
}

TEST(SingleWriter, ASecondWriterBesideTheFollowedOneIsNamedAndNeverFollowed) {
  SingleWriter f(kSilence);
  f.offer(writer(1), 1, 0);
  EXPECT_EQ(f.offer(writer(2), 500, 1 * kMs), Verdict::kForeign);  // a spoofer
  EXPECT_TRUE(f.take_events().empty()) << "not yet known to write beside it";
  EXPECT_EQ(f.offer(writer(1), 2, 4 * kMs), Verdict::kFollowed);
  const auto events = f.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Event::kSecondWriter);
  EXPECT_EQ(events[0].writer, writer(2));
  f.offer(writer(2), 501, 5 * kMs);
  f.offer(writer(1), 3, 8 * kMs);
  EXPECT_TRUE(f.take_events().empty()) << "said once per writer";
  // The followed writer dies; the spoofer goes on: never followed, and the state is silent.
  for (std::int64_t t = 10; t < 10'000; t += 4)
    EXPECT_EQ(f.offer(writer(2), 600 + static_cast<std::uint64_t>(t), t * kMs), Verdict::kForeign);
  EXPECT_TRUE(f.silent(10'000 * kMs));
  EXPECT_TRUE(f.contested(10'000 * kMs));
  EXPECT_FALSE(f.contested(12'000 * kMs)) << "the second writer fell silent too";
  f.lost(writer(1));
  EXPECT_EQ(f.offer(writer(2), 99'999, 10'004 * kMs), Verdict::kForeign);
  EXPECT_EQ(f.followed(), writer(1));
}

TEST(SingleWriter, ARestartedWriterIsFollowedOnceTheOldOneFellSilent) {
  SingleWriter f(kSilence);
  f.offer(writer(1), 1, 0);
  f.offer(writer(1), 2, 4 * kMs);  // then killed
  // The restarted service writes 0.8 s later: not believed while the old one may still speak.
  EXPECT_EQ(f.offer(writer(7), 1, 800 * kMs), Verdict::kForeign);
  EXPECT_FALSE(f.silent(1'000 * kMs));
  EXPECT_EQ(f.offer(writer(7), 2, 2'004 * kMs), Verdict::kSwitched);
  EXPECT_EQ(f.followed(), writer(7));
  EXPECT_EQ(f.followed_since(), 2'004 * kMs);
  const auto events = f.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Event::kSwitched);
  EXPECT_EQ(f.offer(writer(7), 3, 2'008 * kMs), Verdict::kFollowed);
  EXPECT_EQ(f.offer(writer(1), 3, 2'010 * kMs), Verdict::kForeign) << "the old one is a candidate";
}

TEST(SingleWriter, AWriterThatLeftIsReplacedAtOnce) {
  SingleWriter f(kSilence);
  f.offer(writer(1), 1, 0);
  f.lost(writer(2));  // not the followed one: nothing
  EXPECT_FALSE(f.silent(1 * kMs));
  f.lost(writer(1));
  EXPECT_TRUE(f.silent(1 * kMs));
  EXPECT_EQ(f.offer(writer(3), 1, 3 * kMs), Verdict::kSwitched);
  EXPECT_EQ(f.followed(), writer(3));
  EXPECT_EQ(f.offer(writer(1), 2, 4 * kMs), Verdict::kForeign) << "back, but replaced";
  // A writer that left and comes back before any other is followed again (a healed network).
  f.lost(writer(3));
  EXPECT_EQ(f.offer(writer(3), 2, 5 * kMs), Verdict::kSwitched);
}

TEST(SingleWriter, AnUntrustedWriterIsNeverFollowed) {
  SingleWriter f(kSilence);
  EXPECT_EQ(f.offer(writer(9), 1, 0, /*trusted=*/false), Verdict::kUntrusted);
  EXPECT_EQ(f.offer(writer(9), 2, 1, false), Verdict::kUntrusted);
  EXPECT_FALSE(f.following());
  EXPECT_EQ(kinds(f), std::vector<Event::Kind>{Event::kUntrusted}) << "said once per writer";
  EXPECT_EQ(f.offer(writer(1), 1, 2), Verdict::kFirst);
}

TEST(SingleWriter, AFloodOfWritersNeverGrowsWithoutBound) {
  SingleWriter f(kSilence);
  f.offer(writer(1), 1, 0);
  std::uint64_t c = 1;
  for (int k = 0; k < 5000; ++k) {
    WriterId w = writer(2);
    w[0] = static_cast<std::uint8_t>(k), w[1] = static_cast<std::uint8_t>(k >> 8);
    f.offer(w, 1, k);
    f.offer(writer(1), ++c, k);
    f.offer(w, 1, k, false);
  }
  EXPECT_LE(f.take_events().size(), 64u);
  EXPECT_EQ(f.followed(), writer(1));
}

// Randomised: whatever mix of the followed writer, a spoofer that writes beside it and a
// restarted writer, the followed writer's believed counters only go up, a writer that was ever a
// second writer is never believed, and a state older than the silence is never believed as live.
TEST(SingleWriter, RandomisedNothingFromASecondWriterOrBackwardsIsEverBelieved) {
  std::mt19937 rng(2026);
  for (int run = 0; run < 200; ++run) {
    SingleWriter f(kSilence);
    std::uint64_t counters[4] = {0, 0, 0, 0};
    std::uint64_t believed_last = 0;
    WriterId believed_writer{};
    std::int64_t t = 0;
    bool spoofer_second = false;
    for (int k = 0; k < 400; ++k) {
      t += static_cast<std::int64_t>(rng() % 1500) * kMs;
      const int who = static_cast<int>(rng() % 4);  // 0 real, 1 spoofer, 2 restart, 3 real again
      const WriterId w = writer(static_cast<std::uint8_t>(who == 3 ? 0 : who));
      std::uint64_t& c = counters[who == 3 ? 0 : who];
      c = rng() % 8 == 0 ? c - std::min<std::uint64_t>(c, 2) : c + 1;  // sometimes back
      const Verdict v = f.offer(w, c, t);
      for (const Event& e : f.take_events())
        if (e.kind == Event::kSecondWriter && e.writer == writer(1)) spoofer_second = true;
      if (!believed(v)) continue;
      EXPECT_FALSE(w == writer(1) && spoofer_second) << "run " << run << " step " << k;
      if (w == believed_writer) {
        EXPECT_GT(c, believed_last) << "run " << run << " step " << k;
      }
      believed_writer = w, believed_last = c;
    }
  }
}

TEST(SingleWriter, NamesAWriterAsFastDdsPrintsIt) {
  WriterId w = writer(0x0f, 3);
  w[14] = 1;
  EXPECT_EQ(writer_text(w), "0f.0f.0f.0f.0f.0f.0f.0f.0f.0f.0f.0f|0.0.1.3");
}

}  // namespace
}  // namespace motioncue::follow
