// Says on the log when a service cannot see a peer it needs. Every service is "ready" once its
// entities exist, whether or not discovery ever finds anyone: on a network without multicast
// and without --peers or --discovery-server, each would run on talking to nobody. An endpoint
// that has had no DDS match for `patience` is reported, and again every `repeat` until it
// matches; then once more, that it is seen again. Its own thread at normal priority checks
// four times a second (a check reads Fast DDS's matched status: no lock of the sample path).
// What it reports missing is also there for the service's status topic (missing(): an atomic,
// for a real-time loop too).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace motioncue::service {

class MatchWatch {
 public:
  struct Need {
    std::string what;              // e.g. "actuator commands (motioncue-actuators)"
    std::string peer;              // e.g. "actuators": for the status topic
    std::function<int()> matched;  // the endpoint's matched count
  };
  MatchWatch(std::string name, std::vector<Need> needs,
             std::chrono::milliseconds patience = std::chrono::seconds(3),
             std::chrono::milliseconds repeat = std::chrono::seconds(10));
  ~MatchWatch();
  MatchWatch(const MatchWatch&) = delete;
  MatchWatch& operator=(const MatchWatch&) = delete;

  // Bit i: need i is reported missing now (no match for `patience`).
  std::uint32_t missing() const { return missing_.load(std::memory_order_relaxed); }
  // The peers of the needs in `mask`, "washout, actuators" ("" for none); the same peer once.
  std::string peers(std::uint32_t mask) const;

 private:
  void run();

  std::string name_;
  std::vector<Need> needs_;
  std::chrono::milliseconds patience_, repeat_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::atomic<std::uint32_t> missing_{0};
  std::thread thread_;
};

}  // namespace motioncue::service
