#include "motioncue/service/match_watch.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "motioncue/service/service.hpp"

namespace motioncue::service {

MatchWatch::MatchWatch(std::string name, std::vector<Need> needs,
                       std::chrono::milliseconds patience, std::chrono::milliseconds repeat)
    : name_(std::move(name)), needs_(std::move(needs)), patience_(patience), repeat_(repeat) {
  if (needs_.size() > 32) throw std::invalid_argument("MatchWatch: at most 32 needs");
  thread_ = std::thread([this] { run(); });
}

MatchWatch::~MatchWatch() {
  {
    std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

std::string MatchWatch::peers(std::uint32_t mask) const {
  std::vector<std::string> seen;
  std::string out;
  for (std::size_t i = 0; i < needs_.size(); ++i) {
    const std::string& p = needs_[i].peer;
    if ((mask & (1u << i)) == 0 || std::find(seen.begin(), seen.end(), p) != seen.end()) continue;
    seen.push_back(p);
    out += (out.empty() ? "" : ", ") + p;
  }
  return out;
}

void MatchWatch::run() {
  normal_priority();  // started from a thread that may be real-time: this one is not
  using Clock = std::chrono::steady_clock;
  struct State {
    Clock::time_point missing_since{};
    Clock::time_point said{};
    bool missing = false, reported = false;
  };
  std::vector<State> st(needs_.size());
  std::unique_lock<std::mutex> lk(m_);
  while (!cv_.wait_for(lk, std::chrono::milliseconds(250), [this] { return stop_; })) {
    const auto now = Clock::now();
    for (std::size_t i = 0; i < needs_.size(); ++i) {
      State& s = st[i];
      if (needs_[i].matched() > 0) {
        if (s.reported) {
          std::printf("%s: sees %s again\n", name_.c_str(), needs_[i].what.c_str());
          std::fflush(stdout);
        }
        s = State{};
        missing_.fetch_and(~(1u << i), std::memory_order_relaxed);
        continue;
      }
      if (!s.missing) {
        s.missing = true;
        s.missing_since = now;
      }
      if (now - s.missing_since >= patience_ && (!s.reported || now - s.said >= repeat_)) {
        const auto secs =
            std::chrono::duration_cast<std::chrono::seconds>(now - s.missing_since).count();
        std::printf(
            "%s: cannot see %s (no DDS match for %lld s): check the network, the domain, and, "
            "without multicast, --peers or --discovery-server\n",
            name_.c_str(), needs_[i].what.c_str(), static_cast<long long>(secs));
        std::fflush(stdout);
        s.reported = true;
        s.said = now;
        missing_.fetch_or(1u << i, std::memory_order_relaxed);
      }
    }
  }
}

}  // namespace motioncue::service
