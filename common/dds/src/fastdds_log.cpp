#include "fastdds_log.hpp"

#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <map>
#include <memory>
#include <mutex>

namespace motioncue::bus {

namespace {

using eprosima::fastdds::dds::Log;

// Fast DDS's own messages, on stderr under the process's name, each category's 1st to 8th and
// then its 16th, 32nd, 64th, ...: a remote participant retrying a refused handshake, or a flood
// of them, never floods the log. A security error about a remote participant is a refusal of it,
// and says so.
class RateLimitedLog : public eprosima::fastdds::dds::LogConsumer {
 public:
  explicit RateLimitedLog(std::string name) : name_(std::move(name)) {}
  void Consume(const Log::Entry& e) override {
    const std::string category = e.context.category != nullptr ? e.context.category : "?";
    std::lock_guard<std::mutex> lk(m_);
    unsigned long long& n = count_[category];
    ++n;
    if (n > kFirst && (n & (n - 1)) != 0) return;
    const char* kind = e.kind == Log::Error ? "error" : e.kind == Log::Warning ? "warning" : "info";
    const bool refusal = category == "SECURITY" && e.message.find("remote") != std::string::npos;
    std::fprintf(stderr, "%s: %sFast DDS %s %s: %s (%llu %s message%s so far)\n", name_.c_str(),
                 refusal ? "refused participant: " : "", category.c_str(), kind, e.message.c_str(),
                 n, category.c_str(), n == 1 ? "" : "s");
  }

 private:
  static constexpr unsigned long long kFirst = 8;
  const std::string name_;
  std::mutex m_;
  std::map<std::string, unsigned long long> count_;
};

}  // namespace

void route_fastdds_log(const std::string& process_name) {
  static std::once_flag once;
  std::call_once(once, [&] {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<RateLimitedLog>(process_name));
  });
}

}  // namespace motioncue::bus
