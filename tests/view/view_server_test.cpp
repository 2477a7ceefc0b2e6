// The view server end to end in one process: a synthetic recording replayed
// through ViewSource, served by ViewServer on a free port, read by Beast
// HTTP and WebSocket clients as a page would.
#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bsn/host/replay.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "bsn/view/view_server.hpp"

namespace bsn::view {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

class ViewServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mDir = std::filesystem::temp_directory_path() /
           ("bsn_view_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(mDir / "web");
    std::ofstream(mDir / "web" / "index.html") << "<!doctype html><title>bsn view</title>";
    std::ofstream(mDir / "secret.txt") << "outside the web root";
  }
  void TearDown() override { std::filesystem::remove_all(mDir); }

  std::string MakeRecording(unsigned aNodes, double aSeconds, double aLoss) {
    host::SyntheticStreamSettings settings;
    settings.nodes = aNodes;
    settings.seconds = aSeconds;
    settings.frameLossProbability = aLoss;
    settings.seed = 7;
    const std::string path = (mDir / "in.bsnrec").string();
    host::WriteRecording(host::GenerateSyntheticStream(settings), path);
    return path;
  }

  std::filesystem::path mDir;
};

std::pair<unsigned, std::string> Get(uint16_t aPort, const std::string& aTarget) {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), aPort));
  http::request<http::empty_body> request(http::verb::get, aTarget, 11);
  request.set(http::field::host, "127.0.0.1");
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  return {response.result_int(), response.body()};
}

class PageClient {
 public:
  explicit PageClient(uint16_t aPort) : mWs(mIo) {
    tcp::socket& socket = mWs.next_layer();
    socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), aPort));
    mWs.handshake("127.0.0.1", "/ws");
  }
  std::string Read() {
    beast::flat_buffer buffer;
    mWs.read(buffer);
    return beast::buffers_to_string(buffer.data());
  }
  // Reads until a message of aType arrives (at most aLimit messages).
  std::string ReadUntil(const std::string& aType, int aLimit = 2000) {
    for (int i = 0; i < aLimit; ++i) {
      const std::string message = Read();
      if (message.rfind("{\"type\":\"" + aType + "\"", 0) == 0) {
        return message;
      }
    }
    return std::string();
  }
  void Write(const std::string& aText) { mWs.write(net::buffer(aText)); }

 private:
  net::io_context mIo;
  websocket::stream<tcp::socket> mWs;
};

TEST_F(ViewServerTest, ServesThePageTheApiAndStreamsFramesAndStats) {
  const std::string recording = MakeRecording(3, 3.0, 0.05);
  DisplayModel model;
  ViewSource source("file:" + recording + "?speed=4", model);
  ViewServerSettings settings;
  settings.port = 0;
  settings.webRoot = (mDir / "web").string();
  ViewServer server(settings, source, model);
  server.Start();
  source.Start();
  ASSERT_NE(server.Port(), 0);

  const auto page = Get(server.Port(), "/");
  EXPECT_EQ(page.first, 200u);
  EXPECT_NE(page.second.find("bsn view"), std::string::npos);
  EXPECT_EQ(Get(server.Port(), "/../secret.txt").first, 400u);
  EXPECT_EQ(Get(server.Port(), "/missing.js").first, 404u);

  PageClient client(server.Port());
  const std::string hello = client.Read();
  EXPECT_EQ(hello.rfind("{\"type\":\"hello\"", 0), 0u) << hello;
  EXPECT_NE(hello.find("\"replay\":true"), std::string::npos);
  const std::string frame = client.ReadUntil("frame");
  EXPECT_NE(frame.find("\"q\":["), std::string::npos) << frame.substr(0, 200);
  const std::string stats = client.ReadUntil("stats");
  EXPECT_NE(stats.find("\"loss_pct_1s\""), std::string::npos) << stats.substr(0, 200);

  // A replay takes no node commands, and says so; a bad message is answered too.
  client.Write(R"({"cmd":"identify","node":"0x0001","id":"a"})");
  std::string reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("\"id\":\"a\",\"cmd\":\"identify\",\"ok\":false"), std::string::npos) << reply;
  EXPECT_NE(reply.find("cannot take commands"), std::string::npos) << reply;
  client.Write("{\"cmd\":[1]}");
  reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("\"ok\":false"), std::string::npos) << reply;
  client.Write(R"({"cmd":"warp","id":"b"})");
  reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("unknown cmd \\\"warp\\\""), std::string::npos) << reply;

  // Until the end: the page's last stats agree with the SDK's replay of the file.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!source.Ended() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(source.Ended());
  const host::ReplaySummary truth = host::ReplayRecording(recording, nullptr);
  const std::string api = Get(server.Port(), "/api/stats").second;
  for (const host::NodeSummary& node : truth.nodes) {
    const std::string expected = "\"samples_received\":" + std::to_string(node.Primary().loss.samplesReceived) +
                                 ",\"samples_lost\":" + std::to_string(node.Primary().loss.samplesLost);
    EXPECT_NE(api.find(expected), std::string::npos) << expected << "\n" << api.substr(0, 600);
    EXPECT_GT(node.Primary().loss.samplesLost, 0u);  // 5 % frame loss: the figure is not trivially zero
  }
  EXPECT_EQ(source.Counters().samples, truth.counters.samples);
  EXPECT_GT(server.Counters().framesSent, 10u);
  server.Stop();
}

TEST_F(ViewServerTest, PauseSeekAndRecordingFromThePage) {
  const std::string recording = MakeRecording(2, 4.0, 0.0);
  DisplayModel model;
  ViewSource source("file:" + recording, model);
  ViewServerSettings settings;
  settings.port = 0;
  ViewServer server(settings, source, model);
  server.Start();
  source.Start();
  PageClient client(server.Port());
  const std::string out = (mDir / "out.bsnrec").string();
  client.Write("{\"cmd\":\"record_start\",\"path\":\"" + out + "\",\"id\":\"r\"}");
  std::string reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("\"ok\":true"), std::string::npos) << reply;
  client.Write(R"({"cmd":"record_start","path":"/tmp/x.bsnrec"})");
  reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("already running"), std::string::npos) << reply;

  client.Write(R"({"cmd":"pause"})");
  EXPECT_NE(client.ReadUntil("reply").find("\"ok\":true"), std::string::npos);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double pausedAt = source.Position()->seconds;
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(source.Position()->seconds, pausedAt);
  EXPECT_TRUE(source.Position()->paused);
  EXPECT_LT(pausedAt, 3.0);  // paused well before the 4 s end

  client.Write(R"({"cmd":"seek","seconds":3.5})");
  EXPECT_NE(client.ReadUntil("reply").find("\"ok\":true"), std::string::npos);
  client.Write(R"({"cmd":"resume"})");
  EXPECT_NE(client.ReadUntil("reply").find("\"ok\":true"), std::string::npos);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!source.Ended() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(source.Ended());  // 0.5 s left after the seek, not 3.5
  // The seek restarted decoding: the counts are the whole file's, once.
  const host::ReplaySummary truth = host::ReplayRecording(recording, nullptr);
  EXPECT_EQ(source.Counters().samples, truth.counters.samples);

  client.Write(R"({"cmd":"record_stop"})");
  reply = client.ReadUntil("reply");
  EXPECT_NE(reply.find("\"ok\":true"), std::string::npos) << reply;
  const host::ReplaySummary recorded = host::ReplayRecording(out, nullptr);
  EXPECT_GT(recorded.counters.samples, 0u);
  EXPECT_LE(recorded.counters.samples, truth.counters.samples + truth.counters.samples);
  server.Stop();
}

TEST_F(ViewServerTest, AClientThatNeverReadsSlowsNothing) {
  const std::string recording = MakeRecording(24, 6.0, 0.0);
  const host::ReplaySummary truth = host::ReplayRecording(recording, nullptr);
  DisplayModel model;
  ViewSource source("file:" + recording + "?speed=30", model);
  ViewServerSettings settings;
  settings.port = 0;
  settings.frameHz = 120;
  settings.clientQueueFrames = 2;
  settings.socketSendBufferBytes = 4096;
  ViewServer server(settings, source, model);
  server.Start();
  // A page that connects and then never reads: its socket buffers fill.
  net::io_context io;
  websocket::stream<tcp::socket> stalled(io);
  stalled.next_layer().open(tcp::v4());
  stalled.next_layer().set_option(net::socket_base::receive_buffer_size(2048));
  stalled.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server.Port()));
  stalled.handshake("127.0.0.1", "/ws");
  const auto started = std::chrono::steady_clock::now();
  source.Start();
  while (!source.Ended() && std::chrono::steady_clock::now() - started < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(source.Ended());
  EXPECT_LT(seconds, 6.0 / 30.0 + 1.0);  // the recorded pace, not the page's
  EXPECT_EQ(source.Counters().samples, truth.counters.samples);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GT(server.Counters().framesDropped, 0u);
  server.Stop();
}

}  // namespace
}  // namespace bsn::view
