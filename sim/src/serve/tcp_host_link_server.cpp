// TcpHostLinkServer: see tcp_host_link_server.hpp. One io_context thread;
// each client session keeps one write in flight with a queue behind it
// and reads host bytes in a loop (the Beast examples' shape).
#include "bsn/sim/serve/tcp_host_link_server.hpp"

#include <array>
#include <boost/asio.hpp>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace bsn::sim {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {
// After Close(), clients get this long to take what is queued.
constexpr auto kDrainTimeout = std::chrono::seconds(2);
}  // namespace

struct TcpHostLinkServer::Impl : std::enable_shared_from_this<TcpHostLinkServer::Impl> {
  struct Session : std::enable_shared_from_this<Session> {
    explicit Session(tcp::socket aSocket, Impl& aServer) : socket(std::move(aSocket)), server(aServer) {}
    void Start() { Read(); }
    void Read() {
      auto self = shared_from_this();
      socket.async_read_some(asio::buffer(readBuffer), [self](boost::system::error_code aError, size_t aLength) {
        if (aError) {
          self->server.Drop(self, false);
          return;
        }
        self->server.Input(ByteView(self->readBuffer.data(), aLength));
        self->Read();
      });
    }
    void Send(const std::shared_ptr<const std::vector<uint8_t>>& aBytes) {
      if (closed) return;
      queue.push_back(aBytes);
      queued += aBytes->size();
      if (queued > kMaxClientBacklog) {
        server.Drop(shared_from_this(), true);
        return;
      }
      if (!writing) WriteNext();
    }
    void WriteNext() {
      if (queue.empty()) {
        writing = false;
        if (closing) Shutdown();
        return;
      }
      writing = true;
      auto self = shared_from_this();
      auto bytes = queue.front();
      asio::async_write(socket, asio::buffer(*bytes), [self, bytes](boost::system::error_code aError, size_t) {
        self->queued -= bytes->size();
        self->queue.pop_front();
        if (aError) {
          self->server.Drop(self, false);
          return;
        }
        self->WriteNext();
      });
    }
    // Clean end of stream once the queue is sent.
    void CloseWhenSent() {
      closing = true;
      if (!writing) Shutdown();
    }
    void Shutdown() {
      if (closed) return;
      closed = true;
      boost::system::error_code ignored;
      socket.shutdown(tcp::socket::shutdown_both, ignored);
      socket.close(ignored);
    }

    tcp::socket socket;
    Impl& server;
    std::array<uint8_t, 512> readBuffer{};
    std::deque<std::shared_ptr<const std::vector<uint8_t>>> queue;
    size_t queued = 0;
    bool writing = false;
    bool closing = false;
    bool closed = false;
  };

  Impl(const std::string& aHost, uint16_t aPort, InputHandler aOnInput)
      : work(asio::make_work_guard(io)), acceptor(io), drainTimer(io), onInput(std::move(aOnInput)) {
    boost::system::error_code error;
    const asio::ip::address address = asio::ip::make_address(aHost, error);
    if (error) throw std::runtime_error("serve: '" + aHost + "' is not an IP address (expected e.g. 127.0.0.1)");
    const tcp::endpoint endpoint(address, aPort);
    acceptor.open(endpoint.protocol(), error);
    if (!error) acceptor.set_option(tcp::acceptor::reuse_address(true), error);
    if (!error) acceptor.bind(endpoint, error);
    if (!error) acceptor.listen(asio::socket_base::max_listen_connections, error);
    if (error) {
      throw std::runtime_error("serve: cannot listen on " + aHost + ":" + std::to_string(aPort) + ": " +
                               error.message());
    }
    port = acceptor.local_endpoint().port();
  }

  void Run() {
    Accept();
    thread = std::thread([this] { io.run(); });
  }

  void Accept() {
    auto self = shared_from_this();
    acceptor.async_accept([self](boost::system::error_code aError, tcp::socket aSocket) {
      if (aError) return;  // closed
      boost::system::error_code ignored;
      aSocket.set_option(tcp::no_delay(true), ignored);
      auto session = std::make_shared<Session>(std::move(aSocket), *self);
      {
        std::lock_guard<std::mutex> lock(self->mutex);
        self->sessions.insert(session);
        ++self->counters.clientsAccepted;
      }
      session->Start();
      self->Accept();
    });
  }

  void Input(ByteView aBytes) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      counters.bytesIn += aBytes.size;
    }
    if (onInput) onInput(aBytes);
  }

  void Drop(const std::shared_ptr<Session>& aSession, bool aTooSlow) {
    aSession->Shutdown();
    bool last;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (sessions.erase(aSession) != 0 && aTooSlow) ++counters.clientsDropped;
      last = sessions.empty();
    }
    if (closingAll && last) drainTimer.cancel();  // every client has its end of stream
  }

  void Broadcast(ByteView aBytes) {
    auto bytes = std::make_shared<const std::vector<uint8_t>>(aBytes.data, aBytes.data + aBytes.size);
    auto self = shared_from_this();
    asio::post(io, [self, bytes] {
      std::vector<std::shared_ptr<Session>> targets;
      {
        std::lock_guard<std::mutex> lock(self->mutex);
        targets.assign(self->sessions.begin(), self->sessions.end());
      }
      for (auto& session : targets) session->Send(bytes);
    });
  }

  void Close() {
    std::call_once(closeOnce, [this] {
      auto self = shared_from_this();
      asio::post(io, [self] {
        boost::system::error_code ignored;
        self->acceptor.close(ignored);
        std::vector<std::shared_ptr<Session>> targets;
        {
          std::lock_guard<std::mutex> lock(self->mutex);
          targets.assign(self->sessions.begin(), self->sessions.end());
        }
        self->closingAll = true;
        for (auto& session : targets) session->CloseWhenSent();
        self->work.reset();
        if (targets.empty()) return;
        self->drainTimer.expires_after(kDrainTimeout);
        self->drainTimer.async_wait([self](boost::system::error_code aError) {
          if (!aError) self->io.stop();  // a client that does not read keeps no one waiting
        });
      });
      if (thread.joinable()) thread.join();
      // Clients the drain timer gave up on: close them and let their
      // aborted handlers run, so no handler keeps the server alive.
      std::vector<std::shared_ptr<Session>> rest;
      {
        std::lock_guard<std::mutex> lock(mutex);
        rest.assign(sessions.begin(), sessions.end());
        sessions.clear();
      }
      for (auto& session : rest) session->Shutdown();
      rest.clear();
      io.restart();
      io.run();
    });
  }

  asio::io_context io;
  asio::executor_work_guard<asio::io_context::executor_type> work;
  tcp::acceptor acceptor;
  asio::steady_timer drainTimer;
  InputHandler onInput;
  uint16_t port = 0;
  std::thread thread;
  std::once_flag closeOnce;
  bool closingAll = false;  // io thread only
  mutable std::mutex mutex;
  std::set<std::shared_ptr<Session>> sessions;
  TcpServerCounters counters;
};

TcpHostLinkServer::TcpHostLinkServer(const std::string& aHost, uint16_t aPort, InputHandler aOnInput)
    : mImpl(std::make_shared<Impl>(aHost, aPort, std::move(aOnInput))) {
  mImpl->Run();
}

TcpHostLinkServer::~TcpHostLinkServer() { Close(); }

uint16_t TcpHostLinkServer::Port() const { return mImpl->port; }

void TcpHostLinkServer::Broadcast(ByteView aBytes) {
  if (aBytes.size != 0) mImpl->Broadcast(aBytes);
}

void TcpHostLinkServer::Close() { mImpl->Close(); }

size_t TcpHostLinkServer::Clients() const {
  std::lock_guard<std::mutex> lock(mImpl->mutex);
  return mImpl->sessions.size();
}

TcpServerCounters TcpHostLinkServer::Counters() const {
  std::lock_guard<std::mutex> lock(mImpl->mutex);
  return mImpl->counters;
}

void ParseTcpServeUri(const std::string& aUri, std::string& aHost, uint16_t& aPort) {
  const std::string prefix = "tcp://";
  const std::string expected = "expected tcp://HOST:PORT (e.g. tcp://127.0.0.1:5555), got '" + aUri + "'";
  if (aUri.compare(0, prefix.size(), prefix) != 0) throw std::invalid_argument(expected);
  const std::string rest = aUri.substr(prefix.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size()) throw std::invalid_argument(expected);
  aHost = rest.substr(0, colon);
  if (aHost == "localhost") aHost = "127.0.0.1";
  const std::string portText = rest.substr(colon + 1);
  if (portText.find_first_not_of("0123456789") != std::string::npos || portText.size() > 5) {
    throw std::invalid_argument(expected);
  }
  const unsigned long port = std::stoul(portText);
  if (port > 65535) throw std::invalid_argument(expected);
  aPort = static_cast<uint16_t>(port);
}

}  // namespace bsn::sim
