// Real-time serving of a body network's host link: a TCP client on
// loopback receives decodable samples of every node and gets a node
// command's response back; a pseudo-terminal delivers bytes at the baud;
// the sim: URI runs a scenario in process through the host SDK's Stream.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "bsn/host/stream.hpp"
#include "bsn/host/transport.hpp"
#include "bsn/sim/serve/paced_run.hpp"
#include "bsn/sim/serve/pty_host_link.hpp"
#include "bsn/sim/serve/sim_transport.hpp"
#include "bsn/sim/serve/tcp_host_link_server.hpp"

namespace bsn::sim {
namespace {

using namespace std::chrono_literals;

BodyNetworkConfig Walk(uint64_t aSeed, double aSeconds) {
  BodyNetworkConfig config = LowerBody7Preset();
  config.seed = aSeed;
  config.seconds = aSeconds;
  return config;
}

// What a client saw: samples per short address, acks and responses.
struct Seen {
  std::mutex mutex;
  std::condition_variable changed;
  std::map<uint16_t, size_t> samples;
  std::set<uint32_t> acks;                // CommandAck sequences with status ok
  std::map<uint32_t, uint16_t> responses;  // CommandResponse sequence -> node
  void Add(const host::Event& aEvent) {
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto* s = std::get_if<host::OrientationSample>(&aEvent)) {
      if (!(s->header.flags & host::kSampleLost)) ++samples[s->header.shortAddress];
    } else if (const auto* a = std::get_if<host::CommandAckUpdate>(&aEvent)) {
      if (a->status == 0) acks.insert(a->sequence);
    } else if (const auto* r = std::get_if<host::CommandResponseUpdate>(&aEvent)) {
      if (r->status == 0) responses[r->sequence] = r->header.shortAddress;
    }
    changed.notify_all();
  }
};

// lower-body-7 for 6 virtual seconds at 4x real time (1.5 s of wall time),
// served on an ephemeral loopback port; the client connects through the
// host SDK exactly as to a hardware coordinator behind a TCP bridge.
TEST(RealtimeServeTest, TcpClientReceivesEveryNodeAndANodeCommandComesBack) {
  auto network = std::make_unique<BodyNetwork>(Walk(31, 6.0));
  BodyNetwork* raw = network.get();
  PacedRunOptions paced;
  paced.speed = 4.0;
  PacedRun run(std::move(network), paced);
  TcpHostLinkServer server("127.0.0.1", 0, [&run](ByteView aBytes) { run.Inject(aBytes); });
  ASSERT_NE(server.Port(), 0);

  auto stream = host::Stream::Open("tcp://127.0.0.1:" + std::to_string(server.Port()));
  Seen seen;
  stream->Start([&seen](const host::Event& aEvent) { seen.Add(aEvent); });
  // Wait for the client to be accepted before the run starts, so it sees
  // the network form.
  for (int i = 0; i < 200 && server.Clients() == 0; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(server.Clients(), 1u);
  const auto wallStart = std::chrono::steady_clock::now();
  run.Start([&server](TimeUs, ByteView aBytes) { server.Broadcast(aBytes); }, {});

  // Once shank_r streams, ask it to identify; its CommandResponse must come back.
  const uint16_t target = [&] {
    std::unique_lock<std::mutex> lock(seen.mutex);
    seen.changed.wait_for(lock, 3s, [&] { return seen.samples.size() >= 7; });
    return seen.samples.empty() ? uint16_t{0} : seen.samples.rbegin()->first;
  }();
  ASSERT_NE(target, 0);
  host::NodeCommand identify{host::NodeCommand::Kind::kIdentify, target, 2};
  const uint16_t sequence = stream->SendCommand(identify);
  {
    std::unique_lock<std::mutex> lock(seen.mutex);
    EXPECT_TRUE(seen.changed.wait_for(lock, 3s, [&] {
      return seen.acks.count(sequence) != 0 && seen.responses.count(sequence) != 0;
    }));
    EXPECT_EQ(seen.responses[sequence], target);  // the response came from that node
  }
  run.Wait();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  server.Close();
  EXPECT_TRUE(stream->WaitEnded(2s));  // the server's close is a clean end of stream
  EXPECT_EQ(stream->Error(), "");
  stream->Close();
  (void)raw;

  ASSERT_TRUE(run.Finished());
  const BodyNetworkResult& result = run.Result();
  // Paced: 6 virtual seconds at 4x take about 1.5 s of wall time.
  EXPECT_GT(wall, 1.3);
  EXPECT_LT(wall, 6.0);  // generous: sanitizer builds run the network slower
  std::lock_guard<std::mutex> lock(seen.mutex);
  ASSERT_EQ(seen.samples.size(), 7u);  // every node decoded at the client
  size_t total = 0;
  for (const auto& [address, count] : seen.samples) {
    EXPECT_GT(count, 150u) << address;  // ~5 s of streaming at 50 Hz
    total += count;
  }
  EXPECT_EQ(total, result.samplesReceived);  // the client saw what the in-process decoder saw
}

TEST(RealtimeServeTest, ServeUriIsCheckedAndABusyPortIsAnError) {
  std::string host;
  uint16_t port = 0;
  ParseTcpServeUri("tcp://127.0.0.1:5555", host, port);
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 5555);
  EXPECT_THROW(ParseTcpServeUri("udp://127.0.0.1:5555", host, port), std::invalid_argument);
  EXPECT_THROW(ParseTcpServeUri("tcp://127.0.0.1", host, port), std::invalid_argument);
  EXPECT_THROW(ParseTcpServeUri("tcp://127.0.0.1:70000", host, port), std::invalid_argument);
  TcpHostLinkServer first("127.0.0.1", 0, nullptr);
  EXPECT_THROW(TcpHostLinkServer("127.0.0.1", first.Port(), nullptr), std::runtime_error);
}

// The pty delivers what was sent, in order, no faster than the baud, and
// what the host writes comes back as input.
TEST(RealtimeServeTest, PtyDeliversBytesAtTheBaudAndTakesInput) {
  std::mutex mutex;
  std::vector<uint8_t> input;
  std::unique_ptr<PtyHostLink> pty;
  try {
    pty = std::make_unique<PtyHostLink>(115200, [&](ByteView aBytes) {
      std::lock_guard<std::mutex> lock(mutex);
      input.insert(input.end(), aBytes.data, aBytes.data + aBytes.size);
    });
  } catch (const std::runtime_error& error) {
    GTEST_SKIP() << "no pseudo-terminals here: " << error.what();
  }
  const int fd = open(pty->SlavePath().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0) << pty->SlavePath();
  termios tio{};
  ASSERT_EQ(tcgetattr(fd, &tio), 0);
  cfmakeraw(&tio);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 1;
  ASSERT_EQ(tcsetattr(fd, TCSANOW, &tio), 0);

  std::vector<uint8_t> sent(3456);
  for (size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<uint8_t>(i * 7 + (i >> 8));
  const auto start = std::chrono::steady_clock::now();
  pty->Send(ByteView(sent.data(), sent.size()));
  std::vector<uint8_t> received;
  uint8_t buffer[512];
  while (received.size() < sent.size() && std::chrono::steady_clock::now() - start < 3s) {
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n > 0) received.insert(received.end(), buffer, buffer + n);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(received, sent);
  // 3456 octets at 11520 octets/s take 0.30 s; the first 20 ms may burst.
  EXPECT_GT(seconds, 0.26);
  EXPECT_LT(seconds, 1.5);

  const uint8_t command[] = {0x7e, 0x01, 0x02, 0x7e};
  ASSERT_EQ(write(fd, command, sizeof(command)), static_cast<ssize_t>(sizeof(command)));
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (input.size() >= sizeof(command)) break;
    }
    std::this_thread::sleep_for(5ms);
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(input, std::vector<uint8_t>(command, command + sizeof(command)));
  }
  close(fd);
  pty->Close();
  EXPECT_EQ(pty->Dropped(), 0u);
}

// sim:lower-body-7 as fast as possible through Stream::Open: every node's
// samples arrive and the stream ends cleanly at the scenario's end.
TEST(RealtimeServeTest, SimUriStreamsEveryNodeAndEndsCleanly) {
  RegisterSimTransport();
  RegisterSimTransport();  // idempotent
  auto stream = host::Stream::Open("sim:lower-body-7?realtime=0&seconds=5&seed=9");
  EXPECT_NE(stream->Describe().find("lower-body-7"), std::string::npos);
  Seen seen;
  stream->Start([&seen](const host::Event& aEvent) { seen.Add(aEvent); });
  ASSERT_TRUE(stream->WaitEnded(10s));
  EXPECT_EQ(stream->Error(), "");
  stream->Close();
  std::lock_guard<std::mutex> lock(seen.mutex);
  EXPECT_EQ(seen.samples.size(), 7u);
  for (const auto& [address, count] : seen.samples) EXPECT_GT(count, 50u) << address;
}

TEST(RealtimeServeTest, SimUriErrorsSayWhatWasExpected) {
  RegisterSimTransport();
  EXPECT_THROW(host::Stream::Open("sim:lower-body-7?pace=fast"), host::UriError);
  EXPECT_THROW(host::Stream::Open("sim:lower-body-7?seconds=-1"), host::UriError);
  EXPECT_THROW(host::Stream::Open("sim:lower-body-7?realtime=2"), host::UriError);
  try {
    host::Stream::Open("sim:star");
    ADD_FAILURE() << "star has no host link";
  } catch (const host::TransportError& error) {
    EXPECT_NE(std::string(error.what()).find("body"), std::string::npos) << error.what();
  }
  EXPECT_THROW(host::Stream::Open("sim:no-such-scenario"), host::TransportError);
}

}  // namespace
}  // namespace bsn::sim
