#pragma once
// A UDP datagram socket (POSIX, IPv4) for the wire protocol's packets: bound to a local port, sending to
// one peer, receiving without blocking or with a timeout. Errors name the address, the port and the
// system's reason.
#include <cstddef>
#include <cstdint>
#include <string>

namespace robot {

/// An IPv4 address and port.
struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string str() const { return host + ":" + std::to_string(port); }
};

/// Throws std::runtime_error naming the endpoint if its host is not an IPv4 address or its port is out of range.
void checkEndpoint(const Endpoint& e);

/// One non-blocking IPv4 UDP socket. sendTo and receive may be called from different threads (the
/// kernel serialises datagrams); one receiving thread at a time.
class UdpSocket {
 public:
  /// Binds to host:port (port 0: any free port). Throws std::runtime_error naming the endpoint.
  explicit UdpSocket(const Endpoint& local);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// The bound port (the one chosen when 0 was asked).
  int port() const { return port_; }
  /// Sends one datagram; false if the kernel refused it (buffer full, no route): counted, not thrown.
  bool sendTo(const Endpoint& peer, const std::uint8_t* data, std::size_t n);
  /// Receives one datagram into buf (at most capacity bytes), waiting at most timeoutSeconds (0: do not
  /// wait), its sender in *from. Returns its size (a longer one is truncated and reported with its full
  /// size) or −1 if none.
  long receive(std::uint8_t* buf, std::size_t capacity, double timeoutSeconds = 0.0, Endpoint* from = nullptr);

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace robot
