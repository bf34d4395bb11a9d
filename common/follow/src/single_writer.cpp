#include "motioncue/follow/single_writer.hpp"

#include <algorithm>
#include <cstdio>

namespace motioncue::follow {

namespace {
// Writers remembered apart from the followed one: a flood of new writers (a new GUID each)
// forgets the oldest, it never grows memory.
constexpr std::size_t kRemembered = 32;
// Events waiting to be taken: a reader that never takes them keeps the latest.
constexpr std::size_t kEventsKept = 64;
}  // namespace

ParticipantId participant_of(const WriterId& w) {
  ParticipantId p{};
  std::copy(w.begin(), w.begin() + 12, p.begin());
  return p;
}

std::string writer_text(const WriterId& w) {
  std::string out;
  char b[4];
  for (std::size_t i = 0; i < 12; ++i) {
    std::snprintf(b, sizeof b, "%02x", w[i]);
    out += (i ? "." : "") + std::string(b);
  }
  out += "|";
  for (std::size_t i = 12; i < 16; ++i) {
    std::snprintf(b, sizeof b, "%x", w[i]);
    out += (i > 12 ? "." : "") + std::string(b);
  }
  return out;
}

SingleWriter::Candidate& SingleWriter::candidate(const WriterId& w) {
  for (Candidate& c : candidates_)
    if (c.writer == w) return c;
  if (candidates_.size() == kRemembered) candidates_.erase(candidates_.begin());
  candidates_.push_back({w, false});
  return candidates_.back();
}

Verdict SingleWriter::offer(const WriterId& writer, std::uint64_t counter, std::int64_t now_ns,
                            bool trusted) {
  if (!trusted) {
    if (std::find(untrusted_.begin(), untrusted_.end(), writer) == untrusted_.end()) {
      if (untrusted_.size() == kRemembered) untrusted_.erase(untrusted_.begin());
      untrusted_.push_back(writer);
      raise(Event::kUntrusted, writer);
    }
    return Verdict::kUntrusted;
  }
  if (following_ && writer == followed_ && !gone_) {
    if (counter <= counter_) {
      if (!went_back_) raise(Event::kBackwards, writer);
      went_back_ = true;
      return Verdict::kBackwards;
    }
    went_back_ = false;
    // Every candidate seen so far wrote while this writer still writes: two writers at once.
    for (Candidate& c : candidates_)
      if (!c.second) c.second = true, raise(Event::kSecondWriter, c.writer);
    counter_ = counter;
    last_ns_ = now_ns;
    return Verdict::kFollowed;
  }
  if (!following_) {
    following_ = true;
    followed_ = writer, counter_ = counter, last_ns_ = now_ns, since_ns_ = now_ns;
    return Verdict::kFirst;
  }
  Candidate& c = candidate(writer);
  c.last_ns = now_ns;
  if (c.second || !silent(now_ns)) return Verdict::kForeign;
  // The followed writer is silent or gone, and this one never wrote beside it: a restart.
  const WriterId chosen = c.writer;
  candidates_.erase(std::find_if(candidates_.begin(), candidates_.end(),
                                 [&](const Candidate& x) { return x.writer == chosen; }));
  followed_ = chosen, counter_ = counter, last_ns_ = now_ns, since_ns_ = now_ns;
  gone_ = false, went_back_ = false;
  raise(Event::kSwitched, chosen);
  return Verdict::kSwitched;
}

void SingleWriter::raise(Event::Kind k, const WriterId& w) {
  if (events_.size() == kEventsKept) events_.erase(events_.begin());
  events_.push_back({k, w});
}

void SingleWriter::lost(const WriterId& writer) {
  if (following_ && writer == followed_) gone_ = true;
}

std::vector<Event> SingleWriter::take_events() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

}  // namespace motioncue::follow
