// The view's message layer: JSON text, page-command parsing, the per-client
// queue policy, and the display model fed by the real decoder.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bsn/host/decoder.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "bsn/view/client_message.hpp"
#include "bsn/view/client_queue.hpp"
#include "bsn/view/display_model.hpp"
#include "bsn/view/json_writer.hpp"

namespace bsn::view {
namespace {

TEST(JsonWriter, NestsEscapesAndWritesNullForNonFinite) {
  JsonWriter json;
  json.BeginObject()
      .Key("s").String("a\"b\\c\n\x01")
      .Key("n").Number(1.5)
      .Key("nan").Number(std::numeric_limits<double>::quiet_NaN())
      .Key("z").Number(-0.0001, 2)
      .Key("a").BeginArray().Integer(-3).Unsigned(18446744073709551615ull).Bool(true).Null().EndArray()
      .Key("o").BeginObject().EndObject()
      .EndObject();
  EXPECT_EQ(json.Text(),
            "{\"s\":\"a\\\"b\\\\c\\n\\u0001\",\"n\":1.5,\"nan\":null,\"z\":0,"
            "\"a\":[-3,18446744073709551615,true,null],\"o\":{}}");
}

TEST(ClientMessage, ParsesAFlatCommand) {
  const ClientMessage message =
      ClientMessage::Parse(R"( {"cmd":"identify", "node":"0x0003","value":5,"flag":true,"none":null,"p":"a\/b"} )");
  EXPECT_EQ(message.GetString("cmd"), "identify");
  EXPECT_EQ(ParseShortAddress(message.GetString("node")), 3);
  EXPECT_EQ(message.GetNumber("value"), 5.0);
  EXPECT_EQ(message.GetString("p"), "a/b");
  EXPECT_EQ(message.GetNumber("missing", 7.0), 7.0);
  EXPECT_TRUE(message.Has("none"));
}

TEST(ClientMessage, RejectsWhatIsNotAFlatObjectAndSaysWhere) {
  for (const char* bad : {"", "[]", "{\"cmd\":}", "{\"cmd\":\"x\"", "{\"a\":{\"b\":1}}", "{\"a\":1} x", "{cmd:1}"}) {
    EXPECT_THROW(ClientMessage::Parse(bad), ClientMessageError) << bad;
  }
  try {
    ClientMessage::Parse("{\"a\":[1]}");
    FAIL();
  } catch (const ClientMessageError& e) {
    EXPECT_NE(std::string(e.what()).find("offset 5"), std::string::npos) << e.what();
  }
  const ClientMessage message = ClientMessage::Parse("{\"value\":\"5\"}");
  EXPECT_THROW(message.GetNumber("value"), ClientMessageError);
  EXPECT_THROW(message.GetString("cmd"), ClientMessageError);
}

TEST(ClientMessage, ShortAddresses) {
  EXPECT_EQ(ParseShortAddress("all"), 0xFFFF);
  EXPECT_EQ(ParseShortAddress("0x00ff"), 0xFF);
  EXPECT_EQ(ParseShortAddress("42"), 42);
  for (const char* bad : {"", "0x", "0x10000", "-1", "12a", "node"}) {
    EXPECT_THROW(ParseShortAddress(bad), ClientMessageError) << bad;
  }
}

ClientQueue::Message Text(const char* aText) { return std::make_shared<const std::string>(aText); }

TEST(ClientQueue, DropsTheOldestWaitingFrameButNeverANotice) {
  ClientQueue queue(2);
  EXPECT_TRUE(queue.Push(Text("f1"), true));  // in flight at once
  EXPECT_FALSE(queue.Push(Text("n1"), false));
  EXPECT_FALSE(queue.Push(Text("f2"), true));
  EXPECT_FALSE(queue.Push(Text("f3"), true));
  EXPECT_EQ(queue.Dropped(), 0u);
  EXPECT_FALSE(queue.Push(Text("f4"), true));  // f2 goes: two frames already waited
  EXPECT_FALSE(queue.Push(Text("n2"), false));
  EXPECT_EQ(queue.Dropped(), 1u);
  EXPECT_EQ(queue.InFlight(), "f1");  // the one on the wire is never touched
  std::vector<std::string> sent;
  bool more = true;
  while (more) {
    sent.push_back(queue.InFlight());
    more = queue.Pop();
  }
  EXPECT_EQ(sent, (std::vector<std::string>{"f1", "n1", "f3", "f4", "n2"}));
  EXPECT_EQ(queue.SentReplaceable(), 3u);
  EXPECT_TRUE(queue.Push(Text("f5"), true));  // idle again: the caller starts a write
}

TEST(ClientQueue, ABoundedQueueUnderAFloodOfFrames) {
  ClientQueue queue(4);
  queue.Push(Text("first"), true);
  for (int i = 0; i < 10000; ++i) {
    queue.Push(Text("f"), true);
  }
  EXPECT_EQ(queue.Size(), 5u);  // one in flight + four waiting
  EXPECT_EQ(queue.Dropped(), 10000u - 4u);
}

TEST(DisplayModel, FramesCarryLatestOrientationDecimatedSeriesAndLabels) {
  host::SyntheticStreamSettings settings;
  settings.nodes = 3;
  settings.seconds = 2.0;
  settings.rateHz = 100;
  const host::SyntheticStream stream = host::GenerateSyntheticStream(settings);
  DisplayModelSettings modelSettings;
  modelSettings.seriesIntervalUs = 20000;
  DisplayModel model(modelSettings);
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) { model.OnEvent(aEvent); });
  for (const host::RecordedChunk& chunk : stream.chunks) {
    decoder.Feed(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
  }
  EXPECT_EQ(model.SamplesSeen(), decoder.Counters().samples);
  const std::string frame = model.TakeFrame();
  for (const host::SyntheticNodeTruth& truth : stream.truth) {
    EXPECT_NE(frame.find("\"label\":\"" + truth.label + "\""), std::string::npos) << truth.label;
  }
  // 2 s at 100 Hz decimated to 50 Hz: about 100 series points per node.
  size_t points = 0;
  for (size_t at = frame.find("],["); at != std::string::npos; at = frame.find("],[", at + 1)) {
    ++points;
  }
  EXPECT_GT(points, 3u * 90u) << frame.substr(0, 400);
  EXPECT_LT(points, 3u * 110u);
  EXPECT_EQ(frame.rfind("{\"type\":\"frame\",\"seq\":1,", 0), 0u) << frame.substr(0, 80);
  // Nothing new: no frame; the series went out with the first.
  EXPECT_EQ(model.TakeFrame(), "");
  const std::vector<DisplayNodeExtras> extras = model.Extras();
  ASSERT_EQ(extras.size(), 3u);
}

TEST(DisplayModel, CommandAnswersBecomeNotices) {
  DisplayModel model;
  host::CommandResponseUpdate response;
  response.header.shortAddress = 0x0003;
  response.sequence = 9;
  response.type = 10;  // COMMAND_TYPE_IDENTIFY
  model.OnEvent(host::Event(response));
  host::CommandAckUpdate ack;
  ack.sequence = 4;
  model.OnEvent(host::Event(ack));
  const std::vector<std::string> notices = model.TakeNotices();
  ASSERT_EQ(notices.size(), 2u);
  EXPECT_NE(notices[0].find("\"type\":\"command_response\",\"node\":\"0x0003\""), std::string::npos) << notices[0];
  EXPECT_NE(notices[0].find("\"command\":\"identify\""), std::string::npos);
  EXPECT_NE(notices[1].find("\"type\":\"command_ack\",\"sequence\":4"), std::string::npos);
  EXPECT_TRUE(model.TakeNotices().empty());
}

}  // namespace
}  // namespace bsn::view
