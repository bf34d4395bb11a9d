#include "motioncue/service/serial_port.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "motioncue/service/udp_link.hpp"

namespace motioncue::service {

namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    default:
      throw std::runtime_error("serial: " + std::to_string(baud) + " baud is not a standard rate");
  }
}

class UdpSink final : public platform::ByteSink {
 public:
  explicit UdpSink(const std::string& peer) : link_(peer, "0.0.0.0:0") {}
  bool write(const std::uint8_t* data, std::size_t size) override { return link_.send(data, size); }

 private:
  UdpLink link_;
};

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) {
  const speed_t speed = speed_of(baud);
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    throw std::runtime_error(path + (e == EBUSY
                                         ? " is busy: another program holds it exclusively"
                                         : std::string(": cannot open: ") + std::strerror(e)));
  }
  const auto fail = [&](const std::string& why) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path + why);
  };
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
    fail(" is busy: another program holds its lock (flock)");
  termios t{};
  if (::tcgetattr(fd_, &t) != 0)
    fail(" is not a serial device: " + std::string(std::strerror(errno)));
  ::ioctl(fd_, TIOCEXCL);  // nobody else opens it while the platform has it
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, no modem control, no flow control
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &t) != 0)
    fail(": cannot set " + std::to_string(baud) + " baud 8N1: " + std::strerror(errno));
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write(const std::uint8_t* data, std::size_t size) {
  const ssize_t n = ::write(fd_, data, size);
  return n == static_cast<ssize_t>(size);
}

std::unique_ptr<platform::ByteSink> open_output(const std::string& output, int baud) {
  if (output.rfind("serial:", 0) == 0) return std::make_unique<SerialPort>(output.substr(7), baud);
  if (output.rfind("udp:", 0) == 0) return std::make_unique<UdpSink>(output.substr(4));
  throw std::runtime_error("output '" + output + "' is neither serial:PATH nor udp:ADDR:PORT");
}

}  // namespace motioncue::service
