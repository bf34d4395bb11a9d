#include "motioncue/service/udp_link.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "motioncue/config/driver_yaml.hpp"

namespace motioncue::service {

sockaddr_in ipv4_endpoint(const std::string& text) {
  if (!config::is_ipv4_endpoint(text))
    throw std::invalid_argument("'" + text + "' is not ADDR:PORT with an IPv4 address");
  const auto colon = text.rfind(':');
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(std::stoi(text.substr(colon + 1))));
  ::inet_pton(AF_INET, text.substr(0, colon).c_str(), &a.sin_addr);
  return a;
}

int bound_udp_socket(const std::string& bind) {
  const sockaddr_in a = ipv4_endpoint(bind);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("no UDP socket: ") + std::strerror(errno));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot bind " + bind + ": " + std::strerror(e));
  }
  return fd;
}

UdpLink::UdpLink(const std::string& peer, const std::string& bind)
    : fd_(bound_udp_socket(bind)), peer_(ipv4_endpoint(peer)) {}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpLink::send(const std::uint8_t* data, std::size_t size) {
  const ssize_t n = ::sendto(fd_, data, size, MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  return n == static_cast<ssize_t>(size);
}

long UdpLink::receive(std::uint8_t* buf, std::size_t cap) {
  for (int k = 0; k < 16; ++k) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf, cap, MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return -1;  // nothing waiting (or an error the next frame will show as silence)
    if (from.sin_addr.s_addr == peer_.sin_addr.s_addr && from.sin_port == peer_.sin_port)
      return static_cast<long>(n);
    foreign_.fetch_add(1, std::memory_order_relaxed);
  }
  return -1;
}

unsigned short UdpLink::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

}  // namespace motioncue::service
