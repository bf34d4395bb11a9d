// UDP for the motion-base drivers: endpoints as "ADDR:PORT" (IPv4), a bound socket, and a
// platform::DatagramLink to one peer whose calls never block (the servo loop makes them).
#pragma once

#include <netinet/in.h>

#include <atomic>
#include <string>

#include "motioncue/platform/moog_driver.hpp"

namespace motioncue::service {

// "ADDR:PORT" as a socket address; throws std::invalid_argument naming what is wrong.
sockaddr_in ipv4_endpoint(const std::string& text);
// A UDP socket bound to "ADDR:PORT" (port 0: one the system picks), close-on-exec; throws
// std::runtime_error with the system's reason (a port in use, an address not on this computer).
int bound_udp_socket(const std::string& bind);

class UdpLink final : public platform::DatagramLink {
 public:
  UdpLink(const std::string& peer, const std::string& bind);
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  bool send(const std::uint8_t* data, std::size_t size) override;
  // Datagrams from anyone but the peer are dropped and counted (at most 16 a call).
  long receive(std::uint8_t* buf, std::size_t cap) override;
  unsigned long long foreign() const { return foreign_.load(std::memory_order_relaxed); }
  unsigned short local_port() const;

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
  std::atomic<unsigned long long> foreign_{0};
};

}  // namespace motioncue::service
