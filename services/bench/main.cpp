// motioncue-bench: end-to-end latency from an aircraft sample's publication to the platform's
// receipt of the actuator command derived from it, through the three hops (washout,
// actuators, platform: separate processes), at 500 Hz, over UDP loopback and shared memory.
// Also each service's resident memory and CPU use while it runs.
//
// The bench is the flight model here: it publishes the samples itself (origin stamps), and
// reads the latency of every command the platform took from the platform state.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "AircraftMotionPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/offline/track.hpp"
#include "motioncue/service/child_process.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-bench";

struct ProcUse {
  double rss_mb = 0;
  double cpu_s = 0;  // user + system
};

ProcUse proc_use(pid_t pid) {
  ProcUse u;
  std::ifstream st("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(st, line);)
    if (line.rfind("VmRSS:", 0) == 0) u.rss_mb = std::stod(line.substr(6)) / 1024.0;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream is(s.substr(s.rfind(')') + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && is >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  u.cpu_s = (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
  return u;
}

// The latency of each command the platform took since its previous state, by command seq.
void note_latencies(const msg::PlatformState& st, std::map<unsigned long long, double>& us) {
  for (std::size_t i = 0; i < st.taken_count() && i < st.taken_seq().size(); ++i)
    us[st.taken_seq()[i]] = static_cast<double>(st.taken_latency_ns()[i]) / 1e3;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

const char* kChain[3] = {"platform", "actuators", "washout"};

// The chain the bench measures, started here (none with --remote: it runs on another computer).
std::vector<std::unique_ptr<service::Child>> start_chain(const cli::Args& args,
                                                         const std::string& transport, int domain) {
  std::vector<std::unique_ptr<service::Child>> procs;
  if (args.has("--remote")) return procs;
  std::vector<std::string> common{
      "--domain", std::to_string(domain), "--transport", transport,
      "--qos",    args.get("--qos"),      "--streams",   args.get("--streams")};
  if (args.has("--security")) common.insert(common.end(), {"--security", args.get("--security")});
  if (args.has("--cpus")) common.insert(common.end(), {"--cpus", args.get("--cpus")});
  for (const char* svc : kChain) {
    std::vector<std::string> argv{service::own_dir() + "/motioncue-" + svc};
    argv.insert(argv.end(), common.begin(), common.end());
    if (std::string(svc) == "platform") argv.push_back("--engage");
    if (args.has("--realtime")) argv.push_back("--realtime");
    procs.push_back(std::make_unique<service::Child>(
        argv, "/tmp/motioncue-bench-" + std::string(svc) + ".log"));
    if (!procs.back()->wait_for(std::string("motioncue-") + svc + ": ready",
                                std::chrono::seconds(20)))
      throw std::runtime_error(std::string(svc) + " did not start: " + procs.back()->output());
  }
  return procs;
}

// The bench's own participant: the flight model's place, with the bench's identity.
bus::ParticipantOptions bench_participant(const cli::Args& args, const std::string& transport,
                                          int domain) {
  bus::ParticipantOptions po;
  po.domain = domain;
  po.transport = bus::parse_transport(transport);
  po.qos_file = args.get("--qos");
  po.reliable_streams = args.get("--streams") == "reliable";
  if (args.has("--peers")) po.peers = bus::parse_peers(args.get("--peers"));
  if (args.has("--peers-file"))
    for (const std::string& a : service::read_peers_file(args.get("--peers-file")))
      po.peers.push_back(a);
  if (args.has("--discovery-server"))
    po.discovery_servers = bus::parse_servers(args.get("--discovery-server"));
  if (args.has("--security")) {  // the bench's own identity (make-pki.sh makes it)
    po.security_dir = args.get("--security");
    po.role = args.has("--role") ? args.get("--role") : "bench";
  }
  return po;
}

// Each platform state as it arrives (on the reader's thread, so its arrival time is exact): the
// latency of every command it took, and the round trip, on this computer's clock alone, from a
// sample's write here to the arrival here of the first state that took the command made from it
// (which includes the wait for that state: up to one state period, 1 ms at --state-rate 1000).
class StateProbe {
 public:
  explicit StateProbe(bus::Participant& part)
      : state_(part, bus::topic::kPlatformState, part.stream_profile(),
               [this](const msg::PlatformState& x) { note(x); }) {}
  std::size_t matched() const { return state_.matched(); }
  bool engaged() const { return mode_ == static_cast<int>(msg::PlatformMode::ENGAGED); }
  void start() { measuring_ = true; }
  void stop() { state_.stop(); }  // no more notes: the maps are the caller's thread's now
  std::vector<double> latencies() const { return values(latency_us_); }
  std::vector<double> round_trips() const { return values(round_trip_us_); }

 private:
  void note(const msg::PlatformState& x) {
    const std::int64_t now = runtime::monotonic_ns();
    mode_ = static_cast<int>(x.mode());
    if (!measuring_) return;
    std::lock_guard<std::mutex> lk(m_);
    note_latencies(x, latency_us_);
    if (x.taken_count() > 0 && x.header().origin_stamp_ns() > 0)
      round_trip_us_.emplace(x.command_seq(),
                             static_cast<double>(now - x.header().origin_stamp_ns()) / 1e3);
  }
  static std::vector<double> values(const std::map<unsigned long long, double>& by_seq) {
    std::vector<double> v;
    for (const auto& [seq, us] : by_seq) v.push_back(us);
    return v;
  }
  std::mutex m_;
  std::map<unsigned long long, double> latency_us_, round_trip_us_;  // by command seq
  std::atomic<bool> measuring_{false};
  std::atomic<int> mode_{0};
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_;
};

// The uncoordinated roll at `rate` for `n` samples on absolute deadlines; the wall time taken.
double fly(bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType>& out, double rate,
           std::size_t n) {
  const offline::Track track = offline::make_scenario("uncoordinated-roll", rate);
  const auto period = static_cast<std::int64_t>(1e9 / rate);
  msg::AircraftMotion m;
  m.header().epoch(service::new_epoch());  // this run's: every stage follows a restart at once
  std::int64_t deadline = runtime::monotonic_ns();
  const std::int64_t t_start = deadline;
  for (std::size_t k = 0; k < n && !runtime::stop_requested(); ++k) {
    runtime::sleep_until_ns(deadline);
    const auto& s = track.samples[k % track.samples.size()];
    const std::int64_t now = runtime::monotonic_ns();
    m.header().seq(k + 1);
    m.header().sample_time_s(static_cast<double>(k) / rate);
    m.header().origin_stamp_ns(now);
    m.header().stamp_ns(now);
    for (std::size_t i = 0; i < 3; ++i) {
      m.specific_force()[i] = s.f[static_cast<Eigen::Index>(i)];
      m.body_rate()[i] = s.w[static_cast<Eigen::Index>(i)];
    }
    out.write(m);
    deadline += period;
  }
  return static_cast<double>(runtime::monotonic_ns() - t_start) / 1e9;
}

void print_line(const char* what, const std::vector<double>& x) {
  std::printf("  %-10s p50 %7.1f us   p99 %7.1f us   p99.9 %7.1f us   max %7.1f us\n", what,
              percentile(x, 50), percentile(x, 99), percentile(x, 99.9),
              x.empty() ? NAN : *std::max_element(x.begin(), x.end()));
}

void run_transport(const cli::Args& args, const std::string& transport, int domain, double seconds,
                   double rate) {
  service::refuse_unsecured(args);  // before any service is started
  std::vector<std::unique_ptr<service::Child>> procs = start_chain(args, transport, domain);
  const bool remote = args.has("--remote");
  service::RealtimeStart realtime(args, kName);  // the bench is the flight model: real-time too
  bus::Participant part(bench_participant(args, transport, domain));
  bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType> out(
      part, bus::topic::kAircraftMotion, part.stream_profile());
  StateProbe probe(part);
  realtime.raise_new_threads();  // the participant's threads, not this one
  const std::int64_t give_up = runtime::monotonic_ns() + 20'000'000'000;
  while (out.matched() < 1 || probe.matched() < 1) {
    if (runtime::monotonic_ns() > give_up) throw std::runtime_error("the services did not match");
    runtime::sleep_until_ns(runtime::monotonic_ns() + 10'000'000);
  }
  // Let the base engage (about 3 s) before measuring; it takes commands once ENGAGED.
  while (!probe.engaged() && runtime::monotonic_ns() < give_up)
    runtime::sleep_until_ns(runtime::monotonic_ns() + 10'000'000);
  probe.start();
  // Load: CPU hogs at normal priority for the measurement, stopped with it.
  std::vector<std::unique_ptr<service::Child>> hogs;
  for (long h = 0; h < args.get_int("--hogs", 0, 16); ++h)
    hogs.push_back(std::make_unique<service::Child>(
        std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"}, "/dev/null"));
  service::raise_loop_priority(args, kName, service::kFlightPriority);
  const auto n = static_cast<std::size_t>(seconds * rate);
  std::vector<ProcUse> use0;
  for (auto& p : procs) use0.push_back(proc_use(p->pid()));
  const double wall = fly(out, rate, n);
  runtime::sleep_until_ns(runtime::monotonic_ns() + 50'000'000);
  probe.stop();

  const std::vector<double> v = probe.latencies(), rt = probe.round_trips();
  std::printf(
      "%s over %s, %s streams%s: %zu samples at %.0f Hz, %zu commands seen at the platform\n",
      kName,
      transport == "udp"   ? "UDP loopback"
      : transport == "shm" ? "shared memory"
                           : "the network (a split deployment)",
      args.get("--streams").c_str(), args.has("--security") ? ", DDS Security" : "", n, rate,
      v.size());
  // One way (the platform's clock minus this one's): meaningful only on one computer.
  if (!remote) print_line("latency", v);
  print_line("round trip", rt);
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const ProcUse u = proc_use(procs[i]->pid());
    std::printf("  motioncue-%-10s resident %5.1f MB   cpu %5.2f %% of a core\n", kChain[i],
                u.rss_mb, 100.0 * (u.cpu_s - use0[i].cpu_s) / wall);
  }
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) (*it)->stop();
}

int run(cli::Args& args) {
  service::refuse_secure_discovery_server(args);  // before any service it starts
  const double seconds = args.get_double("--seconds"), rate = args.get_double("--rate");
  if (!(seconds > 0) || !(rate > 0)) throw cli::UsageError("--seconds and --rate must be > 0");
  const int domain = static_cast<int>(args.get_int("--domain", 0, 100));
  const std::string which = args.get("--transports");
  if (args.has("--remote")) {
    run_transport(args, "lan", domain, seconds, rate);
    return 0;
  }
  if (which == "udp" || which == "both") run_transport(args, "udp", domain, seconds, rate);
  if (which == "shm" || which == "both") run_transport(args, "shm", domain + 1, seconds, rate);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "End-to-end latency of the three hops, and each service's memory and CPU.",
      [](cli::Args& a) {
        a.option("--seconds", "S", "how long to measure per transport", "20")
            .option("--rate", "HZ", "aircraft sample rate", "500")
            .option("--transports", "udp|shm|both", "which transports to measure", "both")
            .flag("--realtime", "the services and the bench's own loop real-time (root)")
            .option("--hogs", "N", "CPU hogs (normal priority) running while it measures", "0")
            .flag("--remote",
                  "a split deployment: the washout, actuators and platform (engaged, "
                  "--state-rate 1000 for a fine round trip) already run on another computer on "
                  "--domain; over the lan transport, the round trip only (no shared clock)");
      },
      run);
}
