// One DomainParticipant per process, built from the project's XML QoS profiles, with typed
// writers and readers whose QoS come from named profiles (stream, stream_latest, state,
// command). Constructors throw std::runtime_error with a reason on any failure.
#pragma once

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "motioncue/dds/stream_watch.hpp"
#include "motioncue/follow/single_writer.hpp"
#include "motioncue/runtime/runtime.hpp"

namespace motioncue::bus {

using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// Topic names, one per concept.
namespace topic {
inline constexpr const char* kAircraftMotion = "motioncue/aircraft_motion";
inline constexpr const char* kFlightPhase = "motioncue/flight_phase";
inline constexpr const char* kFlightCommand = "motioncue/flight_command";
inline constexpr const char* kPlatformPose = "motioncue/platform_pose";
inline constexpr const char* kActuatorCommand = "motioncue/actuator_command";
inline constexpr const char* kPlatformState = "motioncue/platform_state";
// The same state at 25 Hz and on every change the platform sends at once (an answer, a mode):
// what the instructor's tools follow.
inline constexpr const char* kPlatformStatus = "motioncue/platform_status";
inline constexpr const char* kParamTargets = "motioncue/param_targets";
inline constexpr const char* kParamStatus = "motioncue/param_status";
inline constexpr const char* kMotionCommand = "motioncue/motion_command";
inline constexpr const char* kParamRequest = "motioncue/param_request";
inline constexpr const char* kSupervisorStatus = "motioncue/supervisor_status";
// Display streams (idl/Monitor.idl): the washout's cues and the base's achieved motion, 30 Hz.
inline constexpr const char* kCueMonitor = "motioncue/cue_monitor";
inline constexpr const char* kBaseMonitor = "motioncue/base_monitor";
}  // namespace topic

// A sample's writer (its GUID, 16 bytes), and a matched endpoint's, from its instance handle.
inline follow::WriterId id_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
  follow::WriterId out{};
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), out.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), out.begin() + 12);
  return out;
}
inline follow::WriterId writer_of(const eprosima::fastdds::dds::SampleInfo& info) {
  return id_of(info.sample_identity.writer_guid());
}
inline follow::WriterId endpoint_of(const eprosima::fastdds::dds::InstanceHandle_t& handle) {
  return id_of(eprosima::fastrtps::rtps::iHandle2GUID(handle));
}

// The endpoints an endpoint is matched with, as its match events say (kept on the Fast DDS thread
// that learns of them, under a mutex of its own: nothing on a sample or write path takes it).
class MatchedEndpoints {
 public:
  void update(const eprosima::fastdds::dds::InstanceHandle_t& handle, int change) {
    const follow::WriterId id = endpoint_of(handle);
    std::lock_guard<std::mutex> lk(m_);
    const auto it = std::find(ids_.begin(), ids_.end(), id);
    if (change > 0 && it == ids_.end()) ids_.push_back(id);
    if (change < 0 && it != ids_.end()) ids_.erase(it);
  }
  bool has(const follow::WriterId& id) const {
    std::lock_guard<std::mutex> lk(m_);
    return std::find(ids_.begin(), ids_.end(), id) != ids_.end();
  }
  // Whether an endpoint of this participant is matched.
  bool has_participant(const follow::ParticipantId& p) const {
    std::lock_guard<std::mutex> lk(m_);
    return std::any_of(ids_.begin(), ids_.end(),
                       [&](const follow::WriterId& id) { return follow::participant_of(id) == p; });
  }

 private:
  mutable std::mutex m_;
  std::vector<follow::WriterId> ids_;
};

enum class Transport { kUdpLoopback, kShmLoopback, kLan };
Transport parse_transport(const std::string& s);  // "udp", "shm", "lan"; throws otherwise

// A discovery server to connect to: the one started as `fast-discovery-server -i ID -l HOST -p
// PORT`, whose ID is its position in --discovery-server's list.
struct Endpoint {
  std::string host;  // IPv4 address
  int port = 0;
};

// "HOST:PORT[,HOST:PORT...]" and "ADDR[,ADDR...]" (IPv4), for the options; throws
// std::runtime_error naming the bad entry.
std::vector<Endpoint> parse_servers(const std::string& list);
std::vector<std::string> parse_peers(const std::string& list);

struct ParticipantOptions {
  int domain = 0;  // 0..101
  Transport transport = Transport::kUdpLoopback;
  // Discovery without multicast (the lan transport; either or both): a client of these
  // discovery servers, and/or unicast announcements to these peers' well-known ports.
  std::vector<Endpoint> discovery_servers;
  std::vector<std::string> peers;
  std::string qos_file;           // the XML profiles file
  std::string name;               // participant name, for tools
  bool reliable_streams = false;  // streams reliable (complete recordings) or best effort
  // DDS Security (deploy/security/make-pki.sh): when set, this participant authenticates with
  // the identity of `role` in this directory (ROLE/cert.pem, ROLE/key.pem,
  // ROLE/permissions.p7s; ca.pem and governance.p7s beside them) and talks only to
  // participants that authenticate too, each only on the topics its permissions allow.
  std::string security_dir;
  std::string role;
};

// The files of a role's identity in a security directory, checked: throws std::runtime_error
// naming the first one missing or unreadable, or a key that is not the calling user's own or is
// readable by others. The CA that signed the governance and the
// permissions is DIR/permissions_ca.pem where a site keeps one apart, else DIR/ca.pem (the
// identity CA, as make-pki.sh makes it).
struct SecurityFiles {
  std::string ca, permissions_ca, governance, cert, key, permissions;
  std::string crl;  // DIR/crl.pem, the identity revocation list, if there is one
};
SecurityFiles security_files(const std::string& dir, const std::string& role);

// Everything a Participant would check of `o` before it creates one: the domain, the QoS file
// and its profile, discovery, and the security files (and no dds.sec.* property in the profile
// under --security). Throws std::runtime_error with a reason. For --check.
void check_options(const ParticipantOptions& o);

class Participant {
 public:
  explicit Participant(const ParticipantOptions& o);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name);
  // The QoS profile of the loop-rate streams, as chosen for the whole deployment: "stream"
  // (reliable) or "stream_be"; `latest` for a reader that wants only the newest sample. No
  // stream uses data sharing, so no writer ever waits on a reader's lock (see the XML).
  std::string stream_profile(bool latest = false) const {
    return std::string(latest ? "stream_latest" : "stream") + (reliable_ ? "" : "_be");
  }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }

  bool secure() const { return secure_; }
  // Who wrote a sample. With security: the authenticated identity of the writer's participant
  // (the CN of its certificate, "instructor"), which only an authenticated participant that its
  // permissions let write the topic can have sent; "unknown" if its participant is not (or no
  // longer) discovered. Without security: "unauthenticated" (anyone on the network could have
  // written it; the sample's free-text source says only what the sender claims).
  std::string sender_of(const eprosima::fastdds::dds::SampleInfo& info) const;
  // Why a writer (publish) or reader of `topic` could not be created, as a suffix for the
  // error: under security, what the role's permissions say of it.
  std::string refusal(const std::string& topic, bool publish) const;

 private:
  struct Identities;
  std::unique_ptr<Identities> ids_;
  bool secure_ = false;
  eprosima::fastdds::dds::DomainParticipant* p_ = nullptr;
  bool reliable_ = false;
  std::string role_;
  std::string permissions_xml_;  // verified, under security
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

template <class T, class PubSubType>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic_name, const std::string& profile)
      : p_(p), topic_(topic_name) {
    w_ = p.publisher()->create_datawriter_with_profile(
        p.topic<PubSubType>(topic_name), profile, &matches_,
        eprosima::fastdds::dds::StatusMask::publication_matched());
    if (w_ == nullptr)
      throw std::runtime_error("cannot create writer on " + topic_name + " with profile " +
                               profile + p.refusal(topic_name, true));
  }
  ~Writer() { p_.publisher()->delete_datawriter(w_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the sample was not written. Fast DDS 2.9 throws from a write when data sharing
  // times out (a second) on the interprocess lock of a reader that was killed holding it; that
  // must not take the writer's process down with it. Said once on stderr, counted.
  bool write(T& sample) {
    try {
      return w_->write(&sample);
    } catch (const std::exception& e) {
      if (failures_++ == 0)
        std::fprintf(stderr, "write on %s failed: %s (going on)\n", topic_.c_str(), e.what());
      return false;
    }
  }
  unsigned long long failures() const { return failures_; }
  // This writer's GUID, as a reader's SampleInfo names it (writer_of).
  follow::WriterId id() const { return id_of(w_->guid()); }
  // Until every matched reader acknowledged everything written (reliable), or the timeout.
  bool wait_for_acks(std::chrono::milliseconds timeout) {
    const eprosima::fastrtps::Duration_t d(
        static_cast<int32_t>(timeout.count() / 1000),
        static_cast<uint32_t>((timeout.count() % 1000) * 1'000'000));
    return w_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
  }
  // The readers matched now, as the last match event said: read without a lock. (Fast DDS's
  // get_publication_matched_status takes the writer's mutex, which write() takes too: a
  // normal-priority thread asking while busy computers preempted it held a real-time writer's
  // writes up to 10 ms.)
  int matched() const { return matches_.count.load(std::memory_order_acquire); }
  // Whether a reader of participant `p` is matched: a command for one participant is written
  // once its reader is, not when any reader is (another reader matched first would take the
  // write, and the intended one would miss it).
  bool matched_participant(const follow::ParticipantId& p) const {
    return matches_.readers.has_participant(p);
  }

 private:
  // Counts matches on the Fast DDS thread that learns of them (a store, nothing more).
  struct MatchCount : eprosima::fastdds::dds::DataWriterListener {
    std::atomic<int> count{0};
    MatchedEndpoints readers;
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
      readers.update(s.last_subscription_handle, s.current_count_change);
      count.store(s.current_count, std::memory_order_release);
    }
  };
  MatchCount matches_;
  Participant& p_;
  std::string topic_;
  eprosima::fastdds::dds::DataWriter* w_ = nullptr;
  unsigned long long failures_ = 0;
};

template <class T, class PubSubType>
class Reader {
 public:
  // listen: a listener notes each arrival: its monotonic time (last_arrival_ns, for latency),
  // and that there is something to take, so that take() in a loop polling faster than samples
  // come skips the DDS call (locks and all) when nothing arrived. Samples are still taken in
  // the caller's thread.
  Reader(Participant& p, const std::string& topic_name, const std::string& profile,
         bool listen = false)
      : p_(p), listener_(*this), listening_(listen) {
    create(topic_name, profile, listen);
  }
  // Each valid sample, as it arrives, to on_sample, called on the Fast DDS thread that received
  // it (a listener), in order: no take() and wait() in a thread of the caller's, so one thread
  // wakeup less per sample, in CPU and in latency. on_sample must be quick, must not block,
  // and must guard whatever it shares with other threads. take() and wait() are not for such a
  // reader. It may run before the constructor has returned (Fast DDS can deliver while it
  // creates the reader), so the listener takes through the reader Fast DDS hands it, never
  // through r_. After stop() (or the destructor) returns, on_sample is not running and never
  // runs again, and what it wrote is visible to the caller.
  using OnSample = std::function<void(const T&)>;
  Reader(Participant& p, const std::string& topic_name, const std::string& profile,
         OnSample on_sample)
      : Reader(p, topic_name, profile,
               OnSampleInfo([f = std::move(on_sample)](
                                const T& s, const eprosima::fastdds::dds::SampleInfo&) { f(s); })) {
  }
  // The same, with each sample's SampleInfo (its writer, for Participant::sender_of).
  using OnSampleInfo = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;
  Reader(Participant& p, const std::string& topic_name, const std::string& profile,
         OnSampleInfo on_sample)
      : p_(p), listener_(*this), on_sample_(std::move(on_sample)), listening_(true) {
    create(topic_name, profile, true);
  }
  ~Reader() {
    stop();
    waitset_.detach_condition(r_->get_statuscondition());
    p_.subscriber()->delete_datareader(r_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // No more on_sample calls (see the constructor); idempotent.
  void stop() {
    std::lock_guard<std::mutex> lk(listener_.m);
    listener_.enabled = false;
  }

  // Next valid sample, without blocking. False when there is none. Each sample taken is noted
  // by the stream watch (deadline_misses).
  bool take(T& out) {
    // Each arrival is counted after its sample is in the reader's history: when the count is
    // the one a take that found nothing saw, there is nothing new.
    const std::uint64_t arrived = listener_.arrivals.load(std::memory_order_acquire);
    if (listening_ && !on_sample_ && arrived == drained_at_) return false;
    if (take_from(r_, out, info_)) return true;
    drained_at_ = arrived;
    return false;
  }
  // The SampleInfo of the sample take() returned last.
  const eprosima::fastdds::dds::SampleInfo& info() const { return info_; }
  // Blocks up to `timeout` for data (a WaitSet: wakes on arrival). Without the arrival
  // listener only; with it, poll take() at the loop's own rate.
  bool wait(std::chrono::nanoseconds timeout) {
    eprosima::fastdds::dds::ConditionSeq active;
    const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(secs.count()),
                                           static_cast<uint32_t>((timeout - secs).count()));
    return waitset_.wait(active, d) == ReturnCode_t::RETCODE_OK;
  }
  // The writers matched now, as the last match event said: read without a lock (see
  // Writer::matched()).
  int matched() const { return listener_.matched.load(std::memory_order_acquire); }
  // Whether this writer is matched now (a writer whose participant left is not).
  bool writer_matched(const follow::WriterId& w) const { return listener_.writers.has(w); }
  // When a writer last matched or left (monotonic ns; 0: never).
  std::int64_t last_match_change_ns() const {
    return listener_.matched_at_ns.load(std::memory_order_acquire);
  }
  std::int64_t last_arrival_ns() const {
    return listener_.arrival_ns.load(std::memory_order_acquire);
  }
  // Stream deadline periods (kStreamDeadline) without a sample while the stream ran, counted
  // at take(): meaningful for a reader that takes as samples arrive (waits, or polls faster than
  // the deadline).
  unsigned long long deadline_misses() const { return watch_.misses(); }

 private:
  bool take_from(eprosima::fastdds::dds::DataReader* r, T& out,
                 eprosima::fastdds::dds::SampleInfo& info) {
    while (r->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        watch_.sample(runtime::monotonic_ns());
        return true;
      }
    return false;
  }
  void create(const std::string& topic_name, const std::string& profile, bool listen) {
    using eprosima::fastdds::dds::StatusMask;
    r_ = p_.subscriber()->create_datareader_with_profile(
        p_.topic<PubSubType>(topic_name), profile, &listener_,
        listen ? StatusMask::data_available() << StatusMask::subscription_matched()
               : StatusMask::subscription_matched());
    if (r_ == nullptr)
      throw std::runtime_error("cannot create reader on " + topic_name + " with profile " +
                               profile + p_.refusal(topic_name, false));
    r_->get_statuscondition().set_enabled_statuses(StatusMask::data_available());
    waitset_.attach_condition(r_->get_statuscondition());
  }
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(Reader& r) : reader(r) {}
    Reader& reader;
    std::atomic<std::int64_t> arrival_ns{0};
    std::atomic<std::uint64_t> arrivals{0};
    std::atomic<int> matched{0};  // writers matched, from the last match event
    MatchedEndpoints writers;
    std::atomic<std::int64_t> matched_at_ns{0};
    std::mutex m;  // held while on_sample runs
    bool enabled = true;
    // `dr` is valid here even while create_datareader has not returned (r_ not yet set).
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      writers.update(s.last_publication_handle, s.current_count_change);
      matched_at_ns.store(runtime::monotonic_ns(), std::memory_order_release);
      matched.store(s.current_count, std::memory_order_release);
    }
    void on_data_available(eprosima::fastdds::dds::DataReader* dr) override {
      arrival_ns.store(runtime::monotonic_ns(), std::memory_order_release);
      arrivals.fetch_add(1, std::memory_order_release);
      if (!reader.on_sample_) return;
      std::lock_guard<std::mutex> lk(m);
      while (enabled && reader.take_from(dr, reader.sample_, reader.sample_info_))
        reader.on_sample_(reader.sample_, reader.sample_info_);
    }
  };
  Participant& p_;
  Listener listener_;
  OnSampleInfo on_sample_;
  bool listening_;
  std::uint64_t drained_at_ = ~std::uint64_t{0};    // arrivals when a take last found nothing
  T sample_;                                        // the listener thread's
  eprosima::fastdds::dds::SampleInfo sample_info_;  // the listener thread's
  eprosima::fastdds::dds::SampleInfo info_;         // take()'s
  eprosima::fastdds::dds::DataReader* r_ = nullptr;
  eprosima::fastdds::dds::WaitSet waitset_;
  StreamWatch watch_;
};

template <class PubSubType>
eprosima::fastdds::dds::Topic* Participant::topic(const std::string& name) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  eprosima::fastdds::dds::TypeSupport ts(new PubSubType());
  if (ts.register_type(p_) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot register type for " + name);
  auto* t = p_->create_topic(name, ts.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

}  // namespace motioncue::bus
