// TcpHostLinkServer: serves a coordinator's host link on TCP the way a
// serial-to-TCP bridge in front of a hardware coordinator would: every
// connected client receives every byte sent after it connected, and bytes
// a client writes are handed on as host-link input (host commands). Runs
// its own Boost.Asio thread; Asio stays out of this header. Host only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "bsn/stack/bytes.hpp"

namespace bsn::sim {

struct TcpServerCounters {
  uint64_t clientsAccepted = 0;
  uint64_t clientsDropped = 0;  // too slow: more than kMaxClientBacklog queued
  uint64_t bytesIn = 0;
};

class TcpHostLinkServer {
 public:
  // Queued octets after which a client that does not read is disconnected.
  static constexpr size_t kMaxClientBacklog = 8u << 20;
  using InputHandler = std::function<void(ByteView aBytes)>;

  // Binds and listens on aHost:aPort (port 0: an ephemeral port, see
  // Port()); throws std::runtime_error naming the address if it cannot.
  // aOnInput runs on the server's thread.
  TcpHostLinkServer(const std::string& aHost, uint16_t aPort, InputHandler aOnInput);
  ~TcpHostLinkServer();  // Close()
  TcpHostLinkServer(const TcpHostLinkServer&) = delete;
  TcpHostLinkServer& operator=(const TcpHostLinkServer&) = delete;

  uint16_t Port() const;
  // Thread-safe: queued to every connected client.
  void Broadcast(ByteView aBytes);
  // Sends what is queued, then closes every client (each sees a clean end
  // of stream) and stops listening. Idempotent.
  void Close();
  size_t Clients() const;
  TcpServerCounters Counters() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> mImpl;
};

// "tcp://HOST:PORT" -> host and port; throws std::invalid_argument saying
// what was expected.
void ParseTcpServeUri(const std::string& aUri, std::string& aHost, uint16_t& aPort);

}  // namespace bsn::sim
