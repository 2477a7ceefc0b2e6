// libFuzzer target for the whole NWK/APS receive path of a router: every
// input is one MSDU from a MAC neighbour, fed to NwkDataService ->
// (relay | NLME command handling | APS) with the scheduler run in between,
// as a hostile neighbour could. Invariants: no crash or sanitizer report,
// forwarded frames never exceed the PSDU budget, and the counters account
// for every input frame.
#include <cstdint>
#include <cstdlib>

#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/stack/virtual_scheduler.hpp"
#include "null_mac.hpp"

namespace {

using namespace bsn;
using namespace bsn::nwk;

void Check(bool aCondition) {
  if (!aCondition) std::abort();
}

struct Sink final : NlmeObserver, ApsObserver {
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error, uint16_t, bool) override {}
  void HandleLeft(bool) override {}
  void HandleChildJoined(uint16_t, uint64_t) override {}
  void HandleChildLeft(uint16_t) override {}
  void HandleApsDataConfirm(uint8_t, Error) override {}
  void HandleApsDataIndication(const ApsDataIndication& aIndication) override { Check(aIndication.asdu.size < 128); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* aData, size_t aSize) {
  VirtualScheduler scheduler(1);
  fuzz::NullMac mac;
  Rng rng = scheduler.CreateRng(1);
  Sink sink;
  NwkDataService data(scheduler, mac, rng);
  ApsDataService aps(scheduler, data, sink);
  Nlme nlme(scheduler, mac, data, rng, sink);
  data.SetDataObserver(&aps);
  NetworkParameters saved;
  saved.panId = 0x1a62;
  saved.channel = 13;
  saved.extendedPanId = 0x00124b0000000001;
  NlmeConfig config;
  config.role = DeviceType::kCoordinator;
  if (nlme.RestoreNetwork(config, saved) != Error::kNone) return 0;
  IgnoreError(nlme.PermitJoining(kTimeNever));
  // The input is split into frames at each 0xff 0xfe pair: several frames per run
  // exercise state (duplicate tables, children admitted by rejoin requests).
  size_t start = 0;
  uint64_t frames = 0;
  for (size_t i = 0; i + 1 <= aSize; ++i) {
    const bool boundary = i + 1 < aSize && aData[i] == 0xff && aData[i + 1] == 0xfe;
    if (!boundary && i + 1 != aSize) continue;
    const size_t end = boundary ? i : aSize;
    data.HandleMacData(0x0001, ByteView(aData + start, end - start), 200);
    ++frames;
    scheduler.RunFor(Milliseconds(100));
    start = end + 2;
    i = boundary ? i + 1 : i;
  }
  const NwkCounters& c = data.Counters();
  uint64_t dropped = 0;
  for (uint32_t d : c.rxDropped) dropped += d;
  // Every frame is delivered, relayed or dropped for a counted reason (a
  // rebroadcast that is also delivered counts once as delivered).
  Check(c.rxDelivered + c.rxCommands + c.rxMalformed + c.rxSecured + dropped + c.txForwarded +
            c.txRebroadcast + c.txMacRefused >= frames);
  scheduler.RunFor(Seconds(10));
  return 0;
}
