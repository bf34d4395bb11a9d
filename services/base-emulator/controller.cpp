#include "controller.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "motioncue/config/driver_yaml.hpp"
#include "motioncue/platform/frame_template.hpp"
#include "motioncue/runtime/runtime.hpp"

namespace motioncue::emulator {

namespace {

// A new pseudo-terminal in raw mode, its device reached through `link` (replaced): the master
// side read here, the device held open too so that it never hangs up between writers.
struct Pty {
  explicit Pty(const std::string& link) {
    master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
      throw std::runtime_error(std::string("no pseudo-terminal: ") + std::strerror(errno));
    const std::string dev = ::ptsname(master);
    held = ::open(dev.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    termios t{};
    if (held < 0 || ::tcgetattr(held, &t) != 0)
      throw std::runtime_error(dev + ": " + std::strerror(errno));
    ::cfmakeraw(&t);
    ::tcsetattr(held, TCSANOW, &t);
    ::unlink(link.c_str());
    if (::symlink(dev.c_str(), link.c_str()) != 0)
      throw std::runtime_error("cannot link " + link + " to " + dev + ": " + std::strerror(errno));
  }
  ~Pty() {
    ::close(held);
    ::close(master);
  }
  int master = -1, held = -1;
};

const char* kind_name(platform::FrameReader::Kind k) {
  switch (k) {
    case platform::FrameReader::Kind::kStart:
      return "start";
    case platform::FrameReader::Kind::kFrame:
      return "frame";
    case platform::FrameReader::Kind::kStop:
      return "stop";
  }
  return "?";
}

}  // namespace

int run_controller(const cli::Args& args) {
  const config::DriverConfig c = config::load_driver(args.get("--template"));
  if (c.kind != "template")
    throw cli::UsageError("--template: " + args.get("--template") + " has no template driver");
  platform::FrameReader reader(platform::FrameTemplate(c.start, c.field),
                               platform::FrameTemplate(c.frame, c.field),
                               platform::FrameTemplate(c.stop, c.field));
  std::unique_ptr<Pty> pty;
  int fd = -1;
  if (args.has("--pty")) {
    pty = std::make_unique<Pty>(args.get("--pty"));
    fd = pty->master;
    std::printf("%s: a controller reading %s\n", kName, args.get("--pty").c_str());
  } else {
    fd = bound_socket(args.get("--listen"));
    std::printf("%s: a controller listening on %s\n", kName, args.get("--listen").c_str());
  }
  std::fflush(stdout);
  std::ofstream rec;
  if (args.has("--record")) {
    rec.open(args.get("--record"));
    if (!rec) throw std::runtime_error(args.get("--record") + ": cannot write");
    rec << "t,kind,v1,v2,v3,v4,v5,v6\n";
    rec.precision(9);
  }
  unsigned long long counts[3] = {};
  std::vector<platform::FrameReader::Event> events;
  std::uint8_t buf[4096];
  const double seconds = args.get_double("--seconds");
  const std::int64_t start = runtime::monotonic_ns();
  while (!runtime::stop_requested()) {
    const double now = static_cast<double>(runtime::monotonic_ns() - start) / 1e9;
    if (seconds > 0 && now > seconds) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) continue;
    events.clear();
    reader.feed(buf, static_cast<std::size_t>(n), events);
    for (const auto& e : events) {
      ++counts[static_cast<int>(e.kind)];
      if (!rec) continue;
      rec << now << "," << kind_name(e.kind);
      for (double v : e.values) rec << "," << v;
      rec << "\n";
    }
  }
  std::printf("%s: %llu starts, %llu frames, %llu stops, %llu bytes skipped\n", kName, counts[0],
              counts[1], counts[2], reader.skipped());
  if (!pty) ::close(fd);
  return 0;
}

}  // namespace motioncue::emulator
