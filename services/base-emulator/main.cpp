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

#include "controller.hpp"
#include "motioncue/cli/args.hpp"
#include "motioncue/platform/moog6dof2000e.hpp"
#include "motioncue/runtime/runtime.hpp"

using namespace motioncue;
namespace moog = platform::moog;

using emulator::kName;

namespace motioncue::emulator {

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

}  // namespace motioncue::emulator

namespace {

using emulator::bound_socket;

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

// The MOOG side: each datagram taken by the emulator and answered to its sender; the timers
// and the watchdog run while the host is silent.
class MoogBase {
 public:
  explicit MoogBase(const cli::Args& args)
      : base_(options(args)), inject_(injection(args)), fd_(bound_socket(args.get("--listen"))) {
    if (args.has("--record")) {
      rec_.open(args.get("--record"));
      if (!rec_) throw std::runtime_error(args.get("--record") + ": cannot write");
      rec_ << "t,word,v1,v2,v3,v4,v5,v6,state,faults,f1,f2,f3,f4,f5,f6\n";
    }
    std::printf("%s: listening on %s\n", kName, args.get("--listen").c_str());
    std::fflush(stdout);
  }
  ~MoogBase() { ::close(fd_); }
  MoogBase(const MoogBase&) = delete;
  MoogBase& operator=(const MoogBase&) = delete;

  void run(double seconds) {
    const std::int64_t start = runtime::monotonic_ns();
    while (!runtime::stop_requested()) {
      const double now = static_cast<double>(runtime::monotonic_ns() - start) / 1e9;
      if (seconds > 0 && now > seconds) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) {
        base_.step(now);
        continue;
      }
      answer(now);
    }
    std::printf("%s: %llu frames, %llu invalid, final state %s, faults %s\n", kName, base_.frames(),
                base_.invalid_frames(), moog::state_name(base_.state()),
                base_.faults() ? moog::fault_names(base_.faults()).c_str() : "none");
  }

 private:
  static moog::Emulator::Options options(const cli::Args& args) {
    moog::Emulator::Options o;
    o.engage_s = args.get_double("--engage-s");
    o.park_s = args.get_double("--park-s");
    o.watchdog_s = args.get_double("--watchdog-s");
    return o;
  }
  void answer(double now) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, buf_, sizeof buf_, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return;
    if (first_ < 0) first_ = now;
    if (engaged_ < 0 && base_.state() == moog::State::kEngaged) engaged_ = now;
    const double since = inject_ && inject_->from_engaged ? engaged_ : first_;
    if (inject_ && !injected_ && since >= 0 && now - since >= inject_->after_s) {
      base_.inject(inject_->bit);
      injected_ = true;
    }
    base_.receive(buf_, static_cast<std::size_t>(n), now);
    const moog::Response r = base_.step(now);
    const auto out = moog::encode(r);
    ::sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<const sockaddr*>(&from), len);
    if (rec_) record(rec_, now, buf_, static_cast<std::size_t>(n), r);
  }

  moog::Emulator base_;
  std::optional<Injection> inject_;
  int fd_;
  std::ofstream rec_;
  double first_ = -1, engaged_ = -1;
  bool injected_ = false;
  std::uint8_t buf_[2048];
};

int run(int argc, char** argv) {
  cli::Args args(kName,
                 "A stand-in motion base: a MOOG 6DOF2000E on UDP (its side of the protocol), or "
                 "with --template a hobby controller reading template frames from a pty or UDP.");
  args.option("--listen", "ADDR:PORT", "where the host sends its commands (or frames)",
              "127.0.0.1:991")
      .option("--engage-s", "S", "ENGAGE or START to ENGAGED", "11")
      .option("--park-s", "S", "PARK to IDLE", "5")
      .option("--watchdog-s", "S", "engaged, no command for this long faults the base", "0.1")
      .option("--fault", "NAME@S",
              "latch the fault NAME S seconds after the first frame (NAME@engaged+S: after the "
              "base first reported ENGAGED)")
      .option("--template", "FILE.yaml",
              "a hobby controller instead: the driver.template section of this geometry file "
              "says what it reads")
      .option("--pty", "LINK",
              "with --template: read from a new pseudo-terminal whose device LINK points to "
              "(else UDP on --listen)")
      .option("--record", "FILE.csv", "every frame received (with the answer)")
      .option("--seconds", "S", "stop after this long (0: until stopped)", "0")
      .range("--engage-s", 0, 60, "s")
      .range("--park-s", 0, 60, "s")
      .range("--watchdog-s", 0.01, 10, "s")
      .range("--seconds", 0, 1e7, "s");
  if (!args.parse(argc, argv)) return 0;
  runtime::install_shutdown_handlers();
  if (args.has("--template")) return emulator::run_controller(args);
  MoogBase(args).run(args.get_double("--seconds"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::tool_main(kName, argc, argv, run);
}
