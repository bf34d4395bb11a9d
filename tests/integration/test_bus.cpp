// The bus layer's readers, in one process over loopback (Fast DDS may deliver in-process, on
// the writer's thread: the contracts below hold either way). Each test its own domain.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "PlatformPubSubTypes.h"
#include "motioncue/dds/participant.hpp"

namespace motioncue::bus {
namespace {

ParticipantOptions options(int domain, const char* name) {
  ParticipantOptions o;
  o.domain = domain;
  o.qos_file = std::string(MOTIONCUE_CONFIG_DIR) + "/qos/motioncue.xml";
  o.name = name;
  o.reliable_streams = true;  // every sample, so that counts are exact
  return o;
}

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

using PoseWriter = Writer<msg::PlatformPose, msg::PlatformPosePubSubType>;
using PoseReader = Reader<msg::PlatformPose, msg::PlatformPosePubSubType>;

void write_seq(PoseWriter& w, unsigned long long seq) {
  msg::PlatformPose p;
  p.header().seq(seq);
  ASSERT_TRUE(w.write(p));
}

TEST(Bus, AnOnSampleReaderGetsEverySampleInOrderAndNothingOnceStopped) {
  Participant pub(options(31, "test-pub")), sub(options(31, "test-sub"));
  PoseWriter w(pub, topic::kPlatformPose, pub.stream_profile());
  std::mutex m;
  std::vector<unsigned long long> got;
  PoseReader r(sub, topic::kPlatformPose, sub.stream_profile(), [&](const msg::PlatformPose& p) {
    std::lock_guard<std::mutex> lk(m);
    got.push_back(p.header().seq());
  });
  ASSERT_TRUE(eventually([&] { return w.matched() == 1 && r.matched() == 1; }));
  for (unsigned long long k = 1; k <= 200; ++k) {
    ASSERT_NO_FATAL_FAILURE(write_seq(w, k));
    if (k % 50 == 0) {
      ASSERT_TRUE(w.wait_for_acks(std::chrono::seconds(5)));
    }
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lk(m);
    return got.size() >= 200;
  }));
  r.stop();
  {
    std::lock_guard<std::mutex> lk(m);
    ASSERT_EQ(got.size(), 200u);
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], i + 1);
  }
  for (unsigned long long k = 201; k <= 250; ++k) ASSERT_NO_FATAL_FAILURE(write_seq(w, k));
  w.wait_for_acks(std::chrono::seconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> lk(m);
  EXPECT_EQ(got.size(), 200u) << "on_sample ran after stop()";
}

// Match counts come from match events (no lock of the writer's or the reader's, which a
// real-time write takes too): they rise as endpoints match and fall as they go, for a writer, a
// taking reader and an on-sample reader alike.
TEST(Bus, MatchCountsFollowEndpointsComingAndGoing) {
  Participant pub(options(35, "test-pub")), sub(options(35, "test-sub"));
  PoseWriter w(pub, topic::kPlatformPose, pub.stream_profile());
  EXPECT_EQ(w.matched(), 0);
  auto taking = std::make_unique<PoseReader>(sub, topic::kPlatformPose, sub.stream_profile());
  ASSERT_TRUE(eventually([&] { return w.matched() == 1 && taking->matched() == 1; }));
  auto on_sample =
      std::make_unique<PoseReader>(sub, topic::kPlatformPose, sub.stream_profile(),
                                   PoseReader::OnSample([](const msg::PlatformPose&) {}));
  ASSERT_TRUE(eventually([&] { return w.matched() == 2 && on_sample->matched() == 1; }));
  taking.reset();
  ASSERT_TRUE(eventually([&] { return w.matched() == 1; }));
  {
    PoseWriter second(pub, topic::kPlatformPose, pub.stream_profile());
    ASSERT_TRUE(eventually([&] { return on_sample->matched() == 2 && second.matched() == 1; }));
  }
  ASSERT_TRUE(eventually([&] { return on_sample->matched() == 1; }));
  on_sample.reset();
  ASSERT_TRUE(eventually([&] { return w.matched() == 0; }));
}

// A command is meant for one participant: a writer knows which participants' readers it is
// matched with, and a reader which writers; a sample names its writer, whose participant is the
// one whose reader the writer matched.
TEST(Bus, EndpointsKnowWhichParticipantsTheyAreMatchedWith) {
  Participant a(options(63, "test-a")), b(options(63, "test-b")), c(options(63, "test-c"));
  PoseWriter w(a, topic::kPlatformPose, a.stream_profile());
  auto rb = std::make_unique<PoseReader>(b, topic::kPlatformPose, b.stream_profile());
  ASSERT_TRUE(eventually([&] { return w.matched() == 1 && rb->matched() == 1; }));
  ASSERT_NO_FATAL_FAILURE(write_seq(w, 1));
  msg::PlatformPose p;
  ASSERT_TRUE(eventually([&] { return rb->take(p); }));
  const follow::WriterId writer = writer_of(rb->info());
  EXPECT_TRUE(rb->writer_matched(writer));
  // The reader's participant is b's: the writer's match names it, and not c's.
  PoseWriter wb(b, topic::kPlatformPose, b.stream_profile());
  PoseReader ra(a, topic::kPlatformPose, a.stream_profile());
  ASSERT_TRUE(eventually([&] { return ra.matched() == 2; }));
  ASSERT_NO_FATAL_FAILURE(write_seq(wb, 1));
  ASSERT_TRUE(eventually([&] { return ra.take(p) && writer_of(ra.info()) != writer; }));
  const follow::ParticipantId pb = follow::participant_of(writer_of(ra.info()));
  EXPECT_NE(pb, follow::participant_of(writer));
  EXPECT_TRUE(w.matched_participant(pb));
  PoseWriter wc(c, topic::kPlatformPose, c.stream_profile());
  ASSERT_TRUE(eventually([&] { return ra.matched() == 3; }));
  ASSERT_NO_FATAL_FAILURE(write_seq(wc, 1));
  ASSERT_TRUE(eventually([&] {
    return ra.take(p) && follow::participant_of(writer_of(ra.info())) != pb &&
           writer_of(ra.info()) != writer;
  }));
  const follow::ParticipantId pc = follow::participant_of(writer_of(ra.info()));
  EXPECT_FALSE(w.matched_participant(pc)) << "c has no reader of the topic";
  // b's reader goes: the writer no longer names b.
  rb.reset();
  ASSERT_TRUE(eventually([&] { return !w.matched_participant(pb); }));
  EXPECT_TRUE(ra.writer_matched(writer));
}

TEST(Bus, AListeningReaderTakesWhatArrivedAndCountsMissedDeadlines) {
  Participant pub(options(32, "test-pub")), sub(options(32, "test-sub"));
  PoseWriter w(pub, topic::kPlatformPose, pub.stream_profile());
  PoseReader r(sub, topic::kPlatformPose, sub.stream_profile(), /*listen=*/true);
  ASSERT_TRUE(eventually([&] { return w.matched() == 1 && r.matched() == 1; }));
  msg::PlatformPose p;
  EXPECT_FALSE(r.take(p));
  EXPECT_EQ(r.last_arrival_ns(), 0);

  ASSERT_NO_FATAL_FAILURE(write_seq(w, 1));
  ASSERT_TRUE(eventually([&] { return r.take(p); }));
  EXPECT_EQ(p.header().seq(), 1u);
  EXPECT_GT(r.last_arrival_ns(), 0);
  EXPECT_FALSE(r.take(p));  // nothing new: no DDS call, and no sample

  for (unsigned long long k = 2; k <= 4; ++k) ASSERT_NO_FATAL_FAILURE(write_seq(w, k));
  std::vector<unsigned long long> got;
  ASSERT_TRUE(eventually([&] {
    while (r.take(p)) got.push_back(p.header().seq());
    return got.size() >= 3;
  }));
  EXPECT_EQ(got, (std::vector<unsigned long long>{2, 3, 4}));
  EXPECT_EQ(r.deadline_misses(), 0u);  // the samples came within the 20 ms deadline

  // A writer silent for five deadlines, then back: the reader counts the periods it missed.
  std::this_thread::sleep_for(5 * kStreamDeadline);
  ASSERT_NO_FATAL_FAILURE(write_seq(w, 5));
  ASSERT_TRUE(eventually([&] { return r.take(p); }));
  EXPECT_GE(r.deadline_misses(), 3u);
  EXPECT_LE(r.deadline_misses(), 10u);
}

// Samples that arrive while the reader is being created (a stage started, or restarted, into a
// stream already flowing) must wait for the reader: Fast DDS may deliver before its create call
// has returned, when the reader cannot take yet (a restarted washout crashed so, now and then).
// Hundreds of readers created into a stream at full rate: each gets its samples, none crashes.
TEST(Bus, AnOnSampleReaderCreatedIntoAFlowingStreamWaitsUntilItIsBuilt) {
  Participant wp(options(88, "pump"));
  Participant rp(options(88, "readers"));
  PoseWriter w(wp, topic::kPlatformPose, wp.stream_profile());
  std::atomic<bool> stop{false};
  std::thread pump([&] {
    msg::PlatformPose p;
    for (unsigned long long k = 1; !stop; ++k) {
      p.header().seq(k);
      w.write(p);
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });
  int served = 0;
  for (int i = 0; i < 300; ++i) {
    std::atomic<int> got{0};
    PoseReader r(rp, topic::kPlatformPose, rp.stream_profile(),
                 [&](const msg::PlatformPose&) { got.fetch_add(1); });
    if (eventually([&] { return got.load() > 0; }, std::chrono::seconds(5))) ++served;
  }
  stop = true;
  pump.join();
  EXPECT_EQ(served, 300);
}

}  // namespace
}  // namespace motioncue::bus
