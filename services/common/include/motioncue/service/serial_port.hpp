// Where the template driver's bytes go: a serial port (termios, 8N1, raw, non-blocking,
// exclusive) or a UDP peer. Opening fails fast, with a reason that names the device: missing,
// busy (another program holds it), not a serial device, a rate it does not take.
#pragma once

#include <memory>
#include <string>

#include "motioncue/platform/template_driver.hpp"

namespace motioncue::service {

class SerialPort final : public platform::ByteSink {
 public:
  SerialPort(const std::string& path, int baud);  // throws std::runtime_error
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  // Never blocks: false when the port's buffer did not take it all (counted by the driver).
  bool write(const std::uint8_t* data, std::size_t size) override;

 private:
  int fd_ = -1;
};

// "serial:PATH" at `baud`, or "udp:ADDR:PORT" (sent from any local port).
std::unique_ptr<platform::ByteSink> open_output(const std::string& output, int baud);

}  // namespace motioncue::service
