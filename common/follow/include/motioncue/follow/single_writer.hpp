// One writer per state: which of a topic's writers a reader believes, and what it says of the
// others. Plain C++, time passed in: the console, the washout and the unit tests share it.
//
// DDS lets any participant on the domain write any topic. A state such as the platform's is
// believed from one writer only, the followed one:
//  - the first trusted writer seen is followed;
//  - a sample from the followed writer whose counter (tick or header.seq) is not after the
//    previous one is refused (kBackwards): a repeat, or a writer gone back;
//  - a sample from any other writer is refused (kForeign). Such a writer is a candidate. A
//    candidate that the followed writer writes after (the two interleave) is a second writer
//    (kSecondWriter, said once per writer): it is never followed, whatever happens later;
//  - once the followed writer has been silent for `silence_ns`, or has left (lost()), a
//    candidate that was never a second writer is followed instead (kSwitched): a restarted
//    service. A silent writer is never shown as if it spoke (silent()).
// `trusted` is what the caller knows of a writer's identity: under DDS Security, whether its
// authenticated identity is the role that owns the topic. An untrusted writer is never followed.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace motioncue::follow {

// A DDS writer's GUID: 12 bytes of its participant's prefix, 4 of its entity id.
using WriterId = std::array<std::uint8_t, 16>;
using ParticipantId = std::array<std::uint8_t, 12>;

ParticipantId participant_of(const WriterId& w);
// "0f.a1.….ff|0.0.1.3": the form Fast DDS prints, to name a writer in an alarm or a log.
std::string writer_text(const WriterId& w);

enum class Verdict {
  kFollowed,   // from the followed writer: believe it
  kFirst,      // the first writer: followed from now on, believe it
  kSwitched,   // the followed writer fell silent or left; this one is followed now
  kBackwards,  // the followed writer's counter did not move on: refused
  kForeign,    // another writer: refused
  kUntrusted,  // a writer whose identity does not own the topic: refused
};

// Believe the sample?
inline bool believed(Verdict v) {
  return v == Verdict::kFollowed || v == Verdict::kFirst || v == Verdict::kSwitched;
}

// What a reader should raise an alarm for (each once): a second writer, a counter gone back,
// an untrusted writer, a change of followed writer.
struct Event {
  enum Kind { kSecondWriter, kBackwards, kUntrusted, kSwitched } kind;
  WriterId writer;
};

class SingleWriter {
 public:
  explicit SingleWriter(std::int64_t silence_ns) : silence_ns_(silence_ns) {}

  Verdict offer(const WriterId& writer, std::uint64_t counter, std::int64_t now_ns,
                bool trusted = true);
  // The writer left (its DDS match ended): it can be replaced at once.
  void lost(const WriterId& writer);

  bool following() const { return following_; }
  const WriterId& followed() const { return followed_; }
  // When the followed writer was first believed (ns, the clock offer() is given).
  std::int64_t followed_since() const { return since_ns_; }
  // No writer followed yet, or the followed one silent for silence_ns or gone.
  bool silent(std::int64_t now_ns) const {
    return !following_ || gone_ || now_ns - last_ns_ >= silence_ns_;
  }
  // A second writer, seen beside the followed one, has written within silence_ns: which of the
  // two is the service cannot be told (without DDS Security), so nothing the state says is to
  // confirm a command.
  bool contested(std::int64_t now_ns) const {
    for (const Candidate& c : candidates_)
      if (c.second && now_ns - c.last_ns < silence_ns_) return true;
    return false;
  }
  // The events since the last call, oldest first.
  std::vector<Event> take_events();

 private:
  struct Candidate {
    WriterId writer;
    bool second = false;  // wrote while the followed writer did: never followed
    std::int64_t last_ns = 0;
  };
  Candidate& candidate(const WriterId& w);
  void raise(Event::Kind k, const WriterId& w);

  std::int64_t silence_ns_;
  bool following_ = false, gone_ = false;
  WriterId followed_{};
  std::uint64_t counter_ = 0;
  std::int64_t last_ns_ = 0, since_ns_ = 0;
  bool went_back_ = false;             // said once until the followed writer moves on again
  std::vector<Candidate> candidates_;  // a handful at most: bounded below
  std::vector<WriterId> untrusted_;    // said once each (bounded below)
  std::vector<Event> events_;
};

}  // namespace motioncue::follow
