// bsn node start|stop|rate|mode|calibrate|identify|label --uri URI: sends a
// HostCommand through the coordinator and waits for its CommandAck;
// bsn node commission IEEE CODE / remove IEEE --uri URI: the coordinator's
// admission table (docs/security.md "Commissioning").
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>

#include "bsn/commands.hpp"
#include "bsn/coordinator/key_transport.hpp"
#include "bsn/frame_json.hpp"
#include "bsn/host/stream.hpp"

namespace bsn::tools {

namespace {
struct NodeArgs {
  std::string uri;
  std::string node = "all";
  double timeout = 2.0;
  unsigned value = 0;
  std::string text;
  std::string ieee;
  std::string installCode;
};

const char* AckStatusName(int aStatus) {
  switch (aStatus) {
    case 0:
      return "ok";
    case 1:
      return "unknown node";
    case 2:
      return "invalid argument";
    case 3:
      return "busy";
    case 4:
      return "unsupported";
    default:
      return "unknown status";
  }
}

uint16_t ParseNodeAddress(const std::string& aText) {
  if (aText == "all") {
    return host::NodeCommand::kAllNodes;
  }
  try {
    size_t used = 0;
    const unsigned long value = std::stoul(aText, &used, 0);
    if (used == aText.size() && value <= 0xFFFF) {
      return static_cast<uint16_t>(value);
    }
  } catch (const std::exception&) {
  }
  throw CommandError{2, "--node: expected a short address (e.g. 0x0001) or 'all', got '" + aText + "'"};
}

void Send(const NodeArgs& aArgs, host::NodeCommand aCommand) {
  aCommand.shortAddress = ParseNodeAddress(aArgs.node);
  std::unique_ptr<host::Stream> stream;
  try {
    stream = host::Stream::Open(aArgs.uri);
  } catch (const std::exception& e) {
    throw CommandError{1, e.what()};
  }
  std::mutex mutex;
  std::condition_variable acked;
  bool haveAck = false;
  int status = 0;
  uint16_t sequence = 0;
  bool sent = false;
  stream->Start([&](const host::Event& aEvent) {
    if (const auto* ack = std::get_if<host::CommandAckUpdate>(&aEvent)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (sent && ack->sequence == sequence) {
        haveAck = true;
        status = ack->status;
        acked.notify_all();
      }
    }
  });
  try {
    std::lock_guard<std::mutex> lock(mutex);
    sequence = stream->SendCommand(aCommand);
    sent = true;
  } catch (const std::invalid_argument& e) {
    throw CommandError{2, e.what()};
  } catch (const std::exception& e) {
    throw CommandError{1, e.what()};
  }
  std::unique_lock<std::mutex> lock(mutex);
  const bool gotAck = acked.wait_for(lock, std::chrono::milliseconds(static_cast<int64_t>(aArgs.timeout * 1000)),
                                     [&] { return haveAck; });
  lock.unlock();
  stream->Close();
  if (!gotAck) {
    throw CommandError{1, "no CommandAck for sequence " + std::to_string(sequence) + " within " +
                              std::to_string(aArgs.timeout) + " s"};
  }
  std::printf("sequence %u: %s\n", sequence, AckStatusName(status));
  if (status != 0) {
    throw CommandError{1, std::string("coordinator refused the command: ") + AckStatusName(status)};
  }
}

CLI::App* AddVerb(CLI::App* aParent, const std::string& aName, const std::string& aHelp,
                  const std::shared_ptr<NodeArgs>& aArgs, bool aToNode = true) {
  CLI::App* verb = aParent->add_subcommand(aName, aHelp);
  verb->add_option("--uri", aArgs->uri, "Stream URI of the coordinator (serial:, tcp: or sim:)")->required();
  if (aToNode) verb->add_option("--node", aArgs->node, "Destination short address (e.g. 0x0001) or 'all'");
  verb->add_option("--timeout", aArgs->timeout, "Seconds to wait for the CommandAck")->check(CLI::PositiveNumber);
  return verb;
}

uint64_t ParseIeee(const std::string& aText) {
  try {
    return ParseEui64(aText);
  } catch (const std::invalid_argument& e) {
    throw CommandError{2, "IEEE: expected an EUI-64 of 8 hex octets (e.g. 00:12:4b:00:00:00:10:01 or "
                          "00124b0000001001), got '" + aText + "': " + e.what()};
  }
}

// Length and CRC checked here too, so a typo is named before anything is sent.
std::vector<uint8_t> ParseInstallCode(const std::string& aText) {
  std::vector<uint8_t> code;
  try {
    code = ParseHex(aText);
  } catch (const std::invalid_argument& e) {
    throw CommandError{2, "CODE: expected the install code in hex, got '" + aText + "': " + e.what()};
  }
  if (!coordinator::IsInstallCodeLength(code.size())) {
    throw CommandError{2, "CODE: expected 6, 8, 12 or 16 octets followed by their 2-octet CRC (8, 10, 14 or 18 "
                          "octets), got " + std::to_string(code.size())};
  }
  const size_t keyLength = code.size() - 2;
  const uint16_t crc = coordinator::CalculateInstallCodeCrc(ByteView(code.data(), keyLength));
  if (code[keyLength] != static_cast<uint8_t>(crc) || code[keyLength + 1] != static_cast<uint8_t>(crc >> 8)) {
    char expected[8];
    std::snprintf(expected, sizeof(expected), "%02x%02x", crc & 0xff, crc >> 8);
    throw CommandError{2, "CODE: the last 2 octets must be the CRC-16/X-25 of the code, least significant first (" +
                              std::string(expected) + " for this code)"};
  }
  return code;
}
}  // namespace

void RegisterNodeCommand(CLI::App& aApp) {
  auto args = std::make_shared<NodeArgs>();
  using Kind = host::NodeCommand::Kind;
  CLI::App* command = aApp.add_subcommand("node", "Send a command to nodes through the coordinator");
  command->require_subcommand(1);
  AddVerb(command, "start", "Start streaming", args)->callback([args] { Send(*args, {Kind::kStart}); });
  AddVerb(command, "stop", "Stop streaming", args)->callback([args] { Send(*args, {Kind::kStop}); });
  CLI::App* rate = AddVerb(command, "rate", "Set the sample rate (Hz)", args);
  rate->add_option("hz", args->value, "Sample rate, 10..200 Hz")->required()->check(CLI::Range(10, 200));
  rate->callback([args] { Send(*args, {Kind::kRate, 0, args->value}); });
  CLI::App* mode = AddVerb(command, "mode", "Set the stream mode", args);
  mode->add_option("mode", args->text, "orientation, raw or both")
      ->required()
      ->check(CLI::IsMember({"orientation", "raw", "both"}));
  mode->callback([args] {
    const unsigned value = args->text == "orientation" ? 0 : args->text == "raw" ? 1 : 2;
    Send(*args, {Kind::kMode, 0, value});
  });
  AddVerb(command, "calibrate", "Start the magnetometer calibration", args)->callback([args] {
    Send(*args, {Kind::kCalibrate});
  });
  CLI::App* identify = AddVerb(command, "identify", "Blink the node's LED", args);
  args->value = 5;
  identify->add_option("seconds", args->value, "Blink duration, 1..255 s (default 5)")->check(CLI::Range(1, 255));
  identify->callback([args] { Send(*args, {Kind::kIdentify, 0, args->value}); });
  CLI::App* label = AddVerb(command, "label", "Set the node's label (body segment)", args);
  label->add_option("label", args->text, "Label, 1..15 characters (e.g. thigh_r)")->required();
  label->callback([args] {
    host::NodeCommand c{Kind::kLabel};
    c.label = args->text;
    Send(*args, c);
  });
  CLI::App* commission = AddVerb(command, "commission", "Admit a node by its install code", args, false);
  commission->add_option("ieee", args->ieee, "The node's EUI-64, e.g. 00:12:4b:00:00:00:10:01")->required();
  commission->add_option("code", args->installCode, "Its install code in hex, CRC-16 included (8, 10, 14 or 18 octets)")
      ->required();
  commission->callback([args] {
    host::NodeCommand c{Kind::kCommission};
    c.ieee = ParseIeee(args->ieee);
    c.installCode = ParseInstallCode(args->installCode);
    Send(*args, c);
  });
  CLI::App* remove =
      AddVerb(command, "remove", "Remove a node for good (its keys revoked, the network key rotated)", args, false);
  remove->add_option("ieee", args->ieee, "The node's EUI-64, e.g. 00:12:4b:00:00:00:10:01")->required();
  remove->callback([args] {
    host::NodeCommand c{Kind::kRemove};
    c.ieee = ParseIeee(args->ieee);
    Send(*args, c);
  });
}

}  // namespace bsn::tools
