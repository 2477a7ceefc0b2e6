// Beast sessions of the view server (view_server.hpp): the listener, one
// HTTP session per connection (files and the JSON API), upgraded to a
// WebSocket session on /ws, and the display ticker that feeds every client.
#include "bsn/view/view_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <filesystem>
#include <list>
#include <stdexcept>
#include <thread>

#include "bsn/view/client_queue.hpp"
#include "bsn/view/json_writer.hpp"
#include "static_files.hpp"

namespace bsn::view {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

namespace {

class WebSocketSession;

// State shared by the sessions; touched only on the io_context thread
// (except the atomics the counters read).
struct ServerState {
  ViewSource& source;
  DisplayModel& model;
  ViewServerSettings settings;
  std::list<std::weak_ptr<WebSocketSession>> clients;
  std::atomic<uint64_t> framesSent{0};
  std::atomic<uint64_t> framesDropped{0};
  std::atomic<uint64_t> clientCount{0};
};

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket&& aSocket, ServerState& aState) : mWs(std::move(aSocket)), mState(aState) {}

  void Accept(http::request<http::string_body> aRequest) {
    mWs.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    mWs.async_accept(aRequest, [self = shared_from_this()](beast::error_code aError) { self->OnAccept(aError); });
  }

  void Send(std::shared_ptr<const std::string> aText, bool aReplaceable) {
    if (!mOpen) {
      return;
    }
    const uint64_t droppedBefore = mQueue.Dropped();
    const bool start = mQueue.Push(std::move(aText), aReplaceable);
    mState.framesDropped += mQueue.Dropped() - droppedBefore;
    if (start) {
      WriteNext();
    }
  }

  void Close() {
    if (mOpen) {
      mOpen = false;
      mWs.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
    }
  }

 private:
  void OnAccept(beast::error_code aError) {
    if (aError) {
      return;
    }
    mOpen = true;
    mAccepted = true;
    ++mState.clientCount;
    mState.clients.push_back(weak_from_this());
    JsonWriter hello;
    hello.BeginObject()
        .Key("type").String("hello")
        .Key("uri").String(mState.source.UriText())
        .Key("describe").String(mState.source.Describe())
        .Key("replay").Bool(mState.source.IsReplay())
        .Key("frame_hz").Number(mState.settings.frameHz, 1)
        .EndObject();
    Send(std::make_shared<const std::string>(hello.Take()), false);
    Read();
  }

  void Read() {
    mWs.async_read(mBuffer, [self = shared_from_this()](beast::error_code aError, size_t) { self->OnRead(aError); });
  }

  void OnRead(beast::error_code aError) {
    if (aError) {
      Closed();
      return;
    }
    const std::string text = beast::buffers_to_string(mBuffer.data());
    mBuffer.consume(mBuffer.size());
    Send(std::make_shared<const std::string>(HandleClientMessage(text, mState.source, mState.model)), false);
    Read();
  }

  void WriteNext() {
    mWs.text(true);
    mWs.async_write(net::buffer(mQueue.InFlight()),
                    [self = shared_from_this()](beast::error_code aError, size_t) { self->OnWrite(aError); });
  }

  void OnWrite(beast::error_code aError) {
    if (aError) {
      Closed();
      return;
    }
    const uint64_t sentBefore = mQueue.SentReplaceable();
    const bool more = mQueue.Pop();
    mState.framesSent += mQueue.SentReplaceable() - sentBefore;
    if (more) {
      WriteNext();
    }
  }

  void Closed() {
    if (mAccepted && !mCounted) {
      mCounted = true;
      --mState.clientCount;
    }
    mOpen = false;
  }

  websocket::stream<beast::tcp_stream> mWs;
  ServerState& mState;
  beast::flat_buffer mBuffer;
  ClientQueue mQueue{mState.settings.clientQueueFrames};
  bool mOpen = false;
  bool mAccepted = false;
  bool mCounted = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& aSocket, ServerState& aState) : mStream(std::move(aSocket)), mState(aState) {}

  void Run() { Read(); }

 private:
  void Read() {
    mRequest = {};
    mStream.expires_after(std::chrono::seconds(30));
    http::async_read(mStream, mBuffer, mRequest,
                     [self = shared_from_this()](beast::error_code aError, size_t) { self->OnRead(aError); });
  }

  void OnRead(beast::error_code aError) {
    if (aError) {
      beast::error_code ignored;
      mStream.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    if (websocket::is_upgrade(mRequest)) {
      if (mRequest.target() == "/ws") {
        mStream.expires_never();
        std::make_shared<WebSocketSession>(mStream.release_socket(), mState)->Accept(std::move(mRequest));
        return;
      }
      Respond(http::status::not_found, "text/plain", "WebSocket endpoint is /ws\n");
      return;
    }
    Handle();
  }

  void Handle() {
    const std::string target(mRequest.target());
    if (mRequest.method() != http::verb::get && mRequest.method() != http::verb::head) {
      Respond(http::status::method_not_allowed, "text/plain", "only GET and HEAD\n");
      return;
    }
    if (target == "/api/stats") {
      Respond(http::status::ok, "application/json", BuildApiStats(mState.source));
      return;
    }
    if (target == "/api/status") {
      ServerCounters counters{mState.clientCount, mState.framesSent, mState.framesDropped};
      Respond(http::status::ok, "application/json", BuildStatsMessage(mState.source, mState.model, counters));
      return;
    }
    if (mState.settings.webRoot.empty()) {
      Respond(http::status::not_found, "text/plain",
              "no web root: build the page with tools/build-web.sh or pass --web-root DIR\n");
      return;
    }
    const std::optional<std::string> path = MapTarget(mState.settings.webRoot, target);
    if (!path) {
      Respond(http::status::bad_request, "text/plain", "bad path\n");
      return;
    }
    const std::optional<std::string> body = ReadWholeFile(*path);
    if (!body) {
      Respond(http::status::not_found, "text/plain", "not found: " + target + "\n");
      return;
    }
    Respond(http::status::ok, MimeType(*path), *body);
  }

  void Respond(http::status aStatus, const char* aType, std::string aBody) {
    auto response = std::make_shared<http::response<http::string_body>>(aStatus, mRequest.version());
    response->set(http::field::server, "bsn-view");
    response->set(http::field::content_type, aType);
    response->set(http::field::cache_control, "no-store");
    response->keep_alive(mRequest.keep_alive());
    if (mRequest.method() != http::verb::head) {
      response->body() = std::move(aBody);
    }
    response->prepare_payload();
    http::async_write(mStream, *response,
                      [self = shared_from_this(), response](beast::error_code aError, size_t) {
                        if (aError || !response->keep_alive()) {
                          beast::error_code ignored;
                          self->mStream.socket().shutdown(tcp::socket::shutdown_send, ignored);
                          return;
                        }
                        self->Read();
                      });
  }

  beast::tcp_stream mStream;
  ServerState& mState;
  beast::flat_buffer mBuffer;
  http::request<http::string_body> mRequest;
};

}  // namespace

class ViewServer::Impl {
 public:
  Impl(const ViewServerSettings& aSettings, ViewSource& aSource, DisplayModel& aModel)
      : mState{aSource, aModel, aSettings, {}, {}, {}, {}},
        mAcceptor(mIo),
        mFrameTimer(mIo),
        mStatsTimer(mIo) {}

  void Start() {
    beast::error_code error;
    const net::ip::address address = net::ip::make_address(mState.settings.address, error);
    if (error) {
      throw std::runtime_error("view: bad listen address '" + mState.settings.address + "' (expected e.g. 127.0.0.1)");
    }
    const tcp::endpoint endpoint(address, mState.settings.port);
    mAcceptor.open(endpoint.protocol(), error);
    if (!error) {
      mAcceptor.set_option(net::socket_base::reuse_address(true), error);
      mAcceptor.bind(endpoint, error);
    }
    if (!error) {
      mAcceptor.listen(net::socket_base::max_listen_connections, error);
    }
    if (error) {
      throw std::runtime_error("view: cannot listen on " + mState.settings.address + ":" +
                               std::to_string(mState.settings.port) + ": " + error.message());
    }
    mPort = mAcceptor.local_endpoint().port();
    Accept();
    ScheduleFrame();
    ScheduleStats();
    mThread = std::thread([this] { mIo.run(); });
  }

  void Stop() {
    if (!mThread.joinable()) {
      return;
    }
    net::post(mIo, [this] {
      beast::error_code ignored;
      mAcceptor.close(ignored);
      mFrameTimer.cancel();
      mStatsTimer.cancel();
      ForEachClient([](WebSocketSession& aClient) { aClient.Close(); });
    });
    // Give the close frames a moment, then stop whatever is left.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    mIo.stop();
    mThread.join();
  }

  uint16_t Port() const { return mPort; }

  ServerCounters Counters() const { return {mState.clientCount, mState.framesSent, mState.framesDropped}; }

 private:
  void Accept() {
    mAcceptor.async_accept([this](beast::error_code aError, tcp::socket aSocket) {
      if (aError) {
        return;  // closed at Stop(), or out of descriptors: nothing to serve
      }
      if (mState.settings.socketSendBufferBytes > 0) {
        beast::error_code ignored;
        aSocket.set_option(net::socket_base::send_buffer_size(mState.settings.socketSendBufferBytes), ignored);
      }
      std::make_shared<HttpSession>(std::move(aSocket), mState)->Run();
      Accept();
    });
  }

  template <typename F>
  void ForEachClient(F aFunction) {
    for (auto it = mState.clients.begin(); it != mState.clients.end();) {
      if (std::shared_ptr<WebSocketSession> client = it->lock()) {
        aFunction(*client);
        ++it;
      } else {
        it = mState.clients.erase(it);
      }
    }
  }

  static std::chrono::microseconds Period(double aHz) {
    return std::chrono::microseconds(static_cast<int64_t>(1e6 / (aHz > 0.0 ? aHz : 1.0)));
  }

  void ScheduleFrame() {
    mFrameTimer.expires_after(Period(mState.settings.frameHz));
    mFrameTimer.async_wait([this](beast::error_code aError) {
      if (aError) {
        return;
      }
      OnFrameTick();
      ScheduleFrame();
    });
  }

  void ScheduleStats() {
    mStatsTimer.expires_after(Period(mState.settings.statsHz));
    mStatsTimer.async_wait([this](beast::error_code aError) {
      if (aError) {
        return;
      }
      OnStatsTick();
      ScheduleStats();
    });
  }

  void OnFrameTick() {
    // Notices first, so a reply's consequences never overtake it.
    for (std::string& notice : mState.model.TakeNotices()) {
      auto text = std::make_shared<const std::string>(std::move(notice));
      ForEachClient([&](WebSocketSession& aClient) { aClient.Send(text, false); });
    }
    if (mState.clients.empty()) {
      return;  // nobody watching: keep the series for the first page
    }
    std::string frame = mState.model.TakeFrame();
    if (frame.empty()) {
      return;
    }
    auto text = std::make_shared<const std::string>(std::move(frame));
    ForEachClient([&](WebSocketSession& aClient) { aClient.Send(text, true); });
  }

  void OnStatsTick() {
    mState.source.FlushRecording();
    if (mState.clients.empty()) {
      return;
    }
    auto text = std::make_shared<const std::string>(BuildStatsMessage(mState.source, mState.model, Counters()));
    ForEachClient([&](WebSocketSession& aClient) { aClient.Send(text, true); });
  }

  ServerState mState;
  net::io_context mIo;
  tcp::acceptor mAcceptor;
  net::steady_timer mFrameTimer;
  net::steady_timer mStatsTimer;
  uint16_t mPort = 0;
  std::thread mThread;
};

ViewServer::ViewServer(const ViewServerSettings& aSettings, ViewSource& aSource, DisplayModel& aModel)
    : mImpl(std::make_unique<Impl>(aSettings, aSource, aModel)) {}

ViewServer::~ViewServer() { Stop(); }

void ViewServer::Start() { mImpl->Start(); }
void ViewServer::Stop() { mImpl->Stop(); }
uint16_t ViewServer::Port() const { return mImpl->Port(); }
ServerCounters ViewServer::Counters() const { return mImpl->Counters(); }

std::string FindWebRoot(const std::string& aExplicit, const std::string& aExecutablePath) {
  namespace fs = std::filesystem;
  std::error_code error;
  auto holdsPage = [&](const fs::path& aDir) { return fs::is_regular_file(aDir / "index.html", error); };
  if (!aExplicit.empty()) {
    return holdsPage(aExplicit) ? fs::absolute(aExplicit, error).string() : std::string();
  }
  const fs::path exeDir = fs::absolute(fs::path(aExecutablePath), error).parent_path();
  const fs::path candidates[] = {exeDir / ".." / "web" / "dist", exeDir / ".." / ".." / "web" / "dist",
                                 exeDir / ".." / "share" / "bsn" / "web", fs::path(BSN_VIEW_SOURCE_WEB_DIST)};
  for (const fs::path& candidate : candidates) {
    if (holdsPage(candidate)) {
      return fs::weakly_canonical(candidate, error).string();
    }
  }
  return std::string();
}

}  // namespace bsn::view
