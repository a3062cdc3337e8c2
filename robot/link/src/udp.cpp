#include "robot/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace robot {

namespace {

sockaddr_in address(const Endpoint& e) {
  if (e.port < 0 || e.port > 65535) throw std::runtime_error("UDP port " + std::to_string(e.port) + " of " + e.host + " out of [0, 65535]");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  if (inet_pton(AF_INET, e.host.c_str(), &a.sin_addr) != 1) {
    throw std::runtime_error("'" + e.host + "' is not an IPv4 address (write it as a.b.c.d)");
  }
  return a;
}

}  // namespace

void checkEndpoint(const Endpoint& e) { (void)address(e); }

UdpSocket::UdpSocket(const Endpoint& local) {
  const sockaddr_in a = address(local);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd_);
    throw std::runtime_error("cannot bind UDP " + local.str() + ": " + std::strerror(e));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::sendTo(const Endpoint& peer, const std::uint8_t* data, std::size_t n) {
  const sockaddr_in a = address(peer);
  return ::sendto(fd_, data, n, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a) == static_cast<ssize_t>(n);
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t capacity, double timeoutSeconds, Endpoint* from) {
  if (timeoutSeconds > 0.0) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::ceil(timeoutSeconds * 1e3))) <= 0) return -1;
  }
  sockaddr_in sender{};
  socklen_t len = sizeof sender;
  const ssize_t n = ::recvfrom(fd_, buf, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&sender), &len);
  if (n < 0) return -1;
  if (from) {
    char host[INET_ADDRSTRLEN];
    ::inet_ntop(AF_INET, &sender.sin_addr, host, sizeof host);
    from->host = host;  // short: within the string's small-buffer capacity, no allocation
    from->port = ntohs(sender.sin_port);
  }
  return static_cast<long>(n);
}

}  // namespace robot
