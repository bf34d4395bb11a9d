// motioncue-base-emulator: a stand-in MOOG 6DOF2000E base for users without hardware and for the
// tests. It speaks the base's side of the Ethernet protocol (platform::moog, from public
// descriptions: not checked on a real base) on --listen: each datagram received is taken by the
// emulator (platform::moog::Emulator: states and their timing, watchdog, envelope and range
// faults, a servo model) and answered with the base's response, to its sender. --fault NAME@S
// latches a fault S seconds after the first frame; --record writes every frame received to CSV.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

#include "motioncue/cli/args.hpp"
#include "motioncue/platform/moog6dof2000e.hpp"
#include "motioncue/runtime/runtime.hpp"

using namespace motioncue;
namespace moog = platform::moog;

namespace {

constexpr const char* kName = "motioncue-base-emulator";

std::uint32_t fault_bit(const std::string& name) {
  for (std::uint32_t bit = 1; bit <= 0x8000; bit <<= 1)
    if (moog::fault_names(bit) == name) return bit;
  throw cli::UsageError("--fault: no fault named '" + name + "' (ESTOP, WATCHDOG, ENVELOPE, ...)");
}

struct Injection {
  std::uint32_t bit;
  double after_s;
  bool from_engaged;  // NAME@engaged+S: counted from the first time the base is ENGAGED
};
std::optional<Injection> injection(const cli::Args& args) {
  if (!args.has("--fault")) return std::nullopt;
  const std::string v = args.get("--fault");
  const auto at = v.find('@');
  if (at == std::string::npos) throw cli::UsageError("--fault needs NAME@S or NAME@engaged+S");
  std::string when = v.substr(at + 1);
  const bool engaged = when.rfind("engaged+", 0) == 0;
  if (engaged) when = when.substr(8);
  return Injection{fault_bit(v.substr(0, at)), std::stod(when), engaged};
}

int bound_socket(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) throw cli::UsageError("--listen needs ADDR:PORT");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(std::stoi(listen.substr(colon + 1))));
  if (::inet_pton(AF_INET, listen.substr(0, colon).c_str(), &a.sin_addr) != 1)
    throw cli::UsageError("--listen: '" + listen + "' is no IPv4 address");
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error("cannot listen on " + listen + ": " + std::strerror(errno));
  return fd;
}

// One received frame in the record: its time, the command, and the base's answer.
void record(std::ofstream& out, double t, const std::uint8_t* d, std::size_t n,
            const moog::Response& r) {
  out << t << ",";
  if (const auto c = moog::decode_command(d, n)) {
    out << static_cast<std::uint32_t>(c->word);
    for (float v : c->value) out << "," << v;
  } else {
    out << "invalid,,,,,,";
  }
  out << "," << moog::state_name(r.state) << "," << r.faults;
  for (float v : r.feedback) out << "," << v;
  out << "\n";
}

int run(int argc, char** argv) {
  cli::Args args(kName, "A stand-in MOOG 6DOF2000E motion base on UDP (its side of the protocol).");
  args.option("--listen", "ADDR:PORT", "where the host sends its commands", "127.0.0.1:991")
      .option("--engage-s", "S", "ENGAGE or START to ENGAGED", "11")
      .option("--park-s", "S", "PARK to IDLE", "5")
      .option("--watchdog-s", "S", "engaged, no command for this long faults the base", "0.1")
      .option("--fault", "NAME@S",
              "latch the fault NAME S seconds after the first frame (NAME@engaged+S: after the "
              "base first reported ENGAGED)")
      .option("--record", "FILE.csv", "every frame received, with the answer")
      .option("--seconds", "S", "stop after this long (0: until stopped)", "0")
      .range("--engage-s", 0, 60, "s")
      .range("--park-s", 0, 60, "s")
      .range("--watchdog-s", 0.01, 10, "s")
      .range("--seconds", 0, 1e7, "s");
  if (!args.parse(argc, argv)) return 0;
  moog::Emulator::Options o;
  o.engage_s = args.get_double("--engage-s");
  o.park_s = args.get_double("--park-s");
  o.watchdog_s = args.get_double("--watchdog-s");
  const auto inject = injection(args);
  const double seconds = args.get_double("--seconds");
  std::ofstream rec;
  if (args.has("--record")) {
    rec.open(args.get("--record"));
    if (!rec) throw std::runtime_error(args.get("--record") + ": cannot write");
    rec << "t,word,v1,v2,v3,v4,v5,v6,state,faults,f1,f2,f3,f4,f5,f6\n";
  }
  const int fd = bound_socket(args.get("--listen"));
  runtime::install_shutdown_handlers();
  moog::Emulator base(o);
  std::printf("%s: listening on %s\n", kName, args.get("--listen").c_str());
  std::fflush(stdout);
  const std::int64_t start = runtime::monotonic_ns();
  double first = -1, engaged = -1;
  bool injected = false;
  std::uint8_t buf[2048];
  while (!runtime::stop_requested()) {
    const double now = static_cast<double>(runtime::monotonic_ns() - start) / 1e9;
    if (seconds > 0 && now > seconds) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) {
      base.step(now);  // the timers and the watchdog run while the host is silent
      continue;
    }
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) continue;
    if (first < 0) first = now;
    if (engaged < 0 && base.state() == moog::State::kEngaged) engaged = now;
    const double since = inject && inject->from_engaged ? engaged : first;
    if (inject && !injected && since >= 0 && now - since >= inject->after_s) {
      base.inject(inject->bit);
      injected = true;
    }
    base.receive(buf, static_cast<std::size_t>(n), now);
    const moog::Response r = base.step(now);
    const auto out = moog::encode(r);
    ::sendto(fd, out.data(), out.size(), 0, reinterpret_cast<const sockaddr*>(&from), len);
    if (rec) record(rec, now, buf, static_cast<std::size_t>(n), r);
  }
  std::printf("%s: %llu frames, %llu invalid, final state %s, faults %s\n", kName, base.frames(),
              base.invalid_frames(), moog::state_name(base.state()),
              base.faults() ? moog::fault_names(base.faults()).c_str() : "none");
  ::close(fd);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::tool_main(kName, argc, argv, run);
}
