// libFuzzer target for the trust-centre commands of a router's children
// (docs/security.md "Children of a router"): Update-Device (05-3474
// 4.4.9.3), Remove-Device (4.4.9.4), Tunnel (4.4.9.8), Switch-Key (4.4.9.7)
// and the Transport-Key, plain and APS-secured (4.4.9.2, 4.5.1), and the
// three entry points that parse them from the air (CoordinatorSecurity,
// RouterSecurity, JoinerSecurity::HandleNwkData).
// The first input octet picks the mode, the rest is the frame:
//  0: every parser on the bytes. Invariants: what parses is written again
//     and parses to the same fields with the same command octets; a
//     tunneled frame lies inside the input and is never empty.
//  1: the bytes are the fields of a Transport-Key, APS-secured under a
//     fixed key-transport key: it parses back to the same fields, and the
//     frame with any one bit flipped (position from the input) is refused
//     with the output key wiped.
//  2: the bytes are an NSDU from a neighbour that holds no key (the MAC
//     accepted it unsecured) at the trust centre, a router that holds the
//     network key, and a joiner whose router parent sent it. Invariants:
//     no frame is sent by the trust centre or the router, no key is
//     installed, nothing reaches the APS behind the joiner.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "bsn/coordinator/coordinator_security.hpp"
#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/coordinator/router_security.hpp"
#include "bsn/coordinator/trust_centre_frames.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/nwk/aps_frame.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/stack/byte_reader.hpp"
#include "bsn/stack/virtual_scheduler.hpp"
#include "../nwk/null_mac.hpp"

namespace {

using namespace bsn;
using namespace bsn::coordinator;

void Check(bool aCondition) {
  if (!aCondition) std::abort();
}

constexpr uint8_t kKeyTransportKey[crypto::kAesKeySize] = {0x10, 0x21, 0x32, 0x43, 0x54, 0x65, 0x76, 0x87,
                                                           0x98, 0xa9, 0xba, 0xcb, 0xdc, 0xed, 0xfe, 0x0f};
constexpr uint8_t kNetworkKey[crypto::kAesKeySize] = {0xab, 0xcd, 0xef, 0x01, 0x23, 0x45, 0x67, 0x89,
                                                      0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
// A 16-octet install code with its CRC-16/X-25 (key_transport_test's example).
constexpr uint8_t kInstallCode[kInstallCodeLength] = {0x83, 0xfe, 0xd3, 0x40, 0x7a, 0x93, 0x97, 0x23, 0xa5,
                                                      0xc6, 0x39, 0xb2, 0x69, 0x16, 0xd5, 0x05, 0xc3, 0xb5};

// The APS command octets (identifier onward) of an unsecured APS frame.
ByteView CommandOctets(ByteView aNsdu) {
  nwk::ApsFrame frame;
  Check(nwk::ParseApsFrame(aNsdu, frame) == Error::kNone);
  return frame.payload;
}

void CheckUpdateDevice(ByteView aNsdu) {
  UpdateDevice first;
  if (ParseUpdateDeviceFrame(aNsdu, first) != Error::kNone) return;
  uint8_t out[kUpdateDeviceFrameLength] = {};
  ByteWriter writer(out, sizeof(out));
  Check(WriteUpdateDeviceFrame(first, 0, writer) == Error::kNone);
  Check(CommandOctets(writer.Written()).Equals(CommandOctets(aNsdu)));
  UpdateDevice second;
  Check(ParseUpdateDeviceFrame(writer.Written(), second) == Error::kNone);
  Check(second.deviceIeee == first.deviceIeee && second.deviceShort == first.deviceShort &&
        second.status == first.status);
}

void CheckRemoveDevice(ByteView aNsdu) {
  uint64_t first = 0;
  if (ParseRemoveDeviceFrame(aNsdu, first) != Error::kNone) return;
  uint8_t out[kRemoveDeviceFrameLength] = {};
  ByteWriter writer(out, sizeof(out));
  Check(WriteRemoveDeviceFrame(first, 0, writer) == Error::kNone);
  Check(CommandOctets(writer.Written()).Equals(CommandOctets(aNsdu)));
  uint64_t second = 0;
  Check(ParseRemoveDeviceFrame(writer.Written(), second) == Error::kNone && second == first);
}

void CheckTunnel(ByteView aNsdu) {
  uint64_t first = 0;
  ByteView inner;
  if (ParseTunnelFrame(aNsdu, first, inner) != Error::kNone) return;
  Check(inner.size > 0 && inner.data >= aNsdu.data && inner.data + inner.size == aNsdu.data + aNsdu.size);
  // The trust centre writes only Transport-Keys; a longer inner frame is
  // still parsed (the router relays it, the child's MIC check refuses it).
  uint8_t out[kTunnelledTransportKeyFrameLength] = {};
  ByteWriter writer(out, sizeof(out));
  const Error written = WriteTunnelFrame(first, inner, 0, writer);
  if (inner.size > kSecuredTransportKeyFrameLength) {
    Check(written == Error::kInvalidArgs);
    return;
  }
  Check(written == Error::kNone);
  Check(CommandOctets(writer.Written()).Equals(CommandOctets(aNsdu)));
  uint64_t second = 0;
  ByteView secondInner;
  Check(ParseTunnelFrame(writer.Written(), second, secondInner) == Error::kNone && second == first &&
        secondInner.Equals(inner));
}

void CheckSwitchKey(ByteView aNsdu) {
  uint8_t first = 0;
  if (ParseSwitchKeyFrame(aNsdu, first) != Error::kNone) return;
  uint8_t out[kSwitchKeyFrameLength] = {};
  ByteWriter writer(out, sizeof(out));
  Check(WriteSwitchKeyFrame(first, 0, writer) == Error::kNone);
  uint8_t second = 0;
  Check(ParseSwitchKeyFrame(writer.Written(), second) == Error::kNone && second == first);
}

bool SameKey(const TransportKey& aA, const TransportKey& aB) {
  return std::memcmp(aA.key, aB.key, sizeof(aA.key)) == 0 && aA.sequenceNumber == aB.sequenceNumber &&
         aA.destinationIeee == aB.destinationIeee && aA.sourceIeee == aB.sourceIeee;
}

bool KeyWiped(const TransportKey& aKey) {
  for (uint8_t octet : aKey.key) {
    if (octet != 0) return false;
  }
  return true;
}

void CheckTransportKeys(crypto::AesEngine& aAes, ByteView aNsdu) {
  TransportKey plain;
  if (ParseTransportKeyFrame(aNsdu, plain) == Error::kNone) {
    uint8_t out[kTransportKeyFrameLength] = {};
    ByteWriter writer(out, sizeof(out));
    Check(WriteTransportKeyFrame(plain, 0, writer) == Error::kNone);
    TransportKey again;
    Check(ParseTransportKeyFrame(writer.Written(), again) == Error::kNone && SameKey(plain, again));
  }
  TransportKey secured;
  uint32_t counter = 0;
  const Error error = ParseSecuredTransportKeyFrame(aAes, kKeyTransportKey, aNsdu, secured, counter);
  if (error != Error::kNone) Check(KeyWiped(secured));
}

void ParseEverything(crypto::AesEngine& aAes, ByteView aNsdu) {
  CheckUpdateDevice(aNsdu);
  CheckRemoveDevice(aNsdu);
  CheckTunnel(aNsdu);
  CheckSwitchKey(aNsdu);
  CheckTransportKeys(aAes, aNsdu);
}

void SecuredRoundTrip(crypto::AesEngine& aAes, ByteView aFields) {
  ByteReader reader(aFields);
  TransportKey key;
  uint32_t frameCounter = 0;
  uint8_t apsCounter = 0;
  uint16_t flip = 0;
  if (reader.ReadBytes(key.key, sizeof(key.key)) != Error::kNone || reader.ReadUint8(key.sequenceNumber) != Error::kNone ||
      reader.ReadUint64Le(key.destinationIeee) != Error::kNone || reader.ReadUint64Le(key.sourceIeee) != Error::kNone ||
      reader.ReadUint32Le(frameCounter) != Error::kNone || reader.ReadUint8(apsCounter) != Error::kNone ||
      reader.ReadUint16Le(flip) != Error::kNone) {
    return;
  }
  std::vector<uint8_t> frame(kSecuredTransportKeyFrameLength);  // exact size
  ByteWriter writer(frame.data(), frame.size());
  Check(WriteSecuredTransportKeyFrame(aAes, kKeyTransportKey, key, apsCounter, frameCounter, writer) == Error::kNone);
  Check(writer.Length() == frame.size());
  TransportKey parsed;
  uint32_t parsedCounter = 0;
  Check(ParseSecuredTransportKeyFrame(aAes, kKeyTransportKey, ByteView(frame.data(), frame.size()), parsed,
                                      parsedCounter) == Error::kNone);
  Check(SameKey(key, parsed) && parsedCounter == frameCounter);
  // The network key is encrypted where the command carries it (after the
  // header, the auxiliary header, command identifier and key type). It may
  // equal clear fields the sender chose (the nonce source and counter):
  // the first fuzz run found such a key, which is no leak.
  constexpr size_t kKeyAt = 2 + kApsAuxHeaderLength + 2;
  Check(std::memcmp(frame.data() + kKeyAt, key.key, sizeof(key.key)) != 0);
  const size_t bit = flip % (frame.size() * 8);
  frame[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  TransportKey forged;
  Check(ParseSecuredTransportKeyFrame(aAes, kKeyTransportKey, ByteView(frame.data(), frame.size()), forged,
                                      parsedCounter) != Error::kNone);
  Check(KeyWiped(forged));
}

struct Sink final : nwk::NlmeObserver, nwk::NldeObserver, nwk::NldeDataSink, JoinerObserver {
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error, uint16_t, bool) override {}
  void HandleLeft(bool) override {}
  void HandleChildJoined(uint16_t, uint64_t) override { ++childrenJoined; }
  void HandleChildLeft(uint16_t) override {}
  void HandleNwkData(uint16_t, uint16_t, ByteView, uint8_t) override { ++delivered; }
  Error SendNwkData(uint16_t, ByteView, uint8_t) override {
    ++sent;
    return Error::kNone;
  }
  void HandleNetworkKeyInstalled() override { ++keysInstalled; }
  uint32_t childrenJoined = 0;
  uint32_t delivered = 0;
  uint32_t sent = 0;
  uint32_t keysInstalled = 0;
};

// The NSDU as the three receivers see it from a neighbour without a key.
void EntryPoints(crypto::AesEngine& aAes, uint16_t aSrc, ByteView aNsdu) {
  VirtualScheduler scheduler(1);
  fuzz::NullMac mac;
  Rng rng = scheduler.CreateRng(1);
  Sink nlmeSink;
  nwk::NwkDataService data(scheduler, mac, rng);
  nwk::Nlme nlme(scheduler, mac, data, rng, nlmeSink);

  // Exact-size copy so ASan catches any read past the frame.
  const std::vector<uint8_t> nsdu(aNsdu.data, aNsdu.data + aNsdu.size);
  const ByteView frame(nsdu.data(), nsdu.size());

  Sink centreSink;
  CoordinatorSecurity centre(aAes, nullptr);
  Check(centre.Init(kNetworkKey, 0x00124b00000000c0) == Error::kNone);
  centre.Bind(centreSink, centreSink, centreSink, nlme);
  Check(centre.CommissionNode(0x00124b0000a10001, ByteView(kInstallCode, sizeof(kInstallCode))) == Error::kNone);
  centre.HandleNwkData(aSrc, 0x0000, frame, 200);
  Check(centreSink.sent == 0 && centreSink.childrenJoined == 0 && centre.Counters().updatesReceived == 0);

  Sink routerSink;
  JoinerSecurity routerOwn(scheduler, aAes, nullptr);
  Check(routerOwn.InitWithNetworkKey(0x00124b00000000d0, kNetworkKey) == Error::kNone);
  routerOwn.Bind(routerSink, &routerSink);
  RouterSecurity router(routerOwn, routerSink, nlme);
  Check(router.Init() == Error::kNone);
  router.Bind(routerOwn);
  router.HandleNwkData(aSrc, 0x0001, frame, 200);
  Check(routerSink.sent == 0 && router.Counters().keysRelayed == 0 && router.Counters().removals == 0 &&
        routerSink.delivered == 0);

  // A joiner before HandleJoined: its parent's address is 0xffff, which the
  // fuzzer may claim as the source (worst case: the frame is "from the parent").
  Sink joinerSink;
  JoinerSecurity joiner(scheduler, aAes, nullptr);
  Check(joiner.InitWithInstallCode(0x00124b0000a10001, ByteView(kInstallCode, sizeof(kInstallCode))) == Error::kNone);
  joiner.Bind(joinerSink, &joinerSink);
  joiner.HandleNwkData(aSrc, 0x0002, frame, 200);
  Check(joinerSink.keysInstalled == 0 && joinerSink.delivered == 0 && !joiner.HasNetworkKey());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* aData, size_t aSize) {
  if (aSize < 1) return 0;
  static crypto::SoftwareAesEngine aes;
  const ByteView rest(aData + 1, aSize - 1);
  switch (aData[0] % 3) {
    case 0: {
      const std::vector<uint8_t> nsdu(rest.data, rest.data + rest.size);  // exact size for ASan
      ParseEverything(aes, ByteView(nsdu.data(), nsdu.size()));
      break;
    }
    case 1:
      SecuredRoundTrip(aes, rest);
      break;
    default:
      if (rest.size < 2) return 0;
      EntryPoints(aes, static_cast<uint16_t>(rest.data[0] | rest.data[1] << 8), ByteView(rest.data + 2, rest.size - 2));
      break;
  }
  return 0;
}
