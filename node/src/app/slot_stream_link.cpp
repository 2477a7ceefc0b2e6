// SlotStreamLink: beacons to the network clock and the stream device.
#include "bsn/node/app/slot_stream_link.hpp"

#include <cstring>

#include "bsn/mac/security/network_security.hpp"

namespace bsn::node {

SlotStreamLink::SlotStreamLink(Scheduler& aScheduler, phy::Radio& aRadio, const mac::NetworkTimeSource& aLocalClock)
    : mScheduler(aScheduler), mRadio(aRadio), mLocalClock(aLocalClock) {}

void SlotStreamLink::StartStream(const mac::BsnDeviceConfig& aConfig, uint32_t aSamplePeriodUs) {
  mSource.SetRingDropCounter(nullptr);
  mDevice.reset();
  mDevice.emplace(mScheduler, mRadio, mSource);
  mDevice->Configure(aConfig);
  mKeyTaken = false;  // the fresh device holds no key yet
  FollowNetworkKey();
  mSource.StartStream(aSamplePeriodUs, &mDevice->Counters().overflow);
  mStreaming = true;
}

void SlotStreamLink::FollowNetworkKey() {
  if (mMacSecurity == nullptr || !mDevice) return;
  // The network key as the MAC holds it now (key id mode 1 lookup of the
  // network's key source and index); the slot frames use it implicitly.
  const mac::KeyDescriptor* key = mMacSecurity->Tables().LookupKey(
      mac::MakeIndexLookup(mac::KeyIdMode::kIndex, mMacSecurity->GetDefaultKeySource(), mac::kNetworkKeyIndex));
  if (key == nullptr || (mKeyTaken && std::memcmp(mKey, key->key, sizeof(mKey)) == 0)) return;
  std::memcpy(mKey, key->key, sizeof(mKey));
  mKeyTaken = true;
  mac::BsnDeviceSecurity security;
  security.aes = mAes;
  std::memcpy(security.key, key->key, sizeof(security.key));
  security.extendedAddress = mOwnAddress;
  // The MAC's counter goes on under the new key: a nonce never repeats
  // under one key, and the coordinator's replay check needs no reset.
  security.frameCounter = &mMacSecurity->FrameCounter();
  mDevice->SetSecurity(security);
}

void SlotStreamLink::StopStream() {
  mStreaming = false;
  if (mDevice) mDevice->Stop();
}

void SlotStreamLink::HandleTrackedBeacon(const mac::TrackedBeacon& aBeacon) {
  TimeUs networkTime = 0;
  if (mac::ParseBeaconTimestamp(aBeacon.payload, networkTime) == Error::kNone) {
    mDiscipline.AddSync(mLocalClock.LocalTimeAt(aBeacon.sfdTime), networkTime);
  }
  if (!mStreaming) return;
  // A rotation (JoinerSecurity's Switch-Key or self-switch) changed the
  // MAC's key: this superframe's slot frames go under the new one.
  FollowNetworkKey();
  mDevice->HandleBeacon(aBeacon);
}

bool SlotStreamLink::HandleScheduleTxDone(Error aStatus, TimeUs aSfdTime) {
  return mStreaming && mDevice->HandleTxDone(aStatus, aSfdTime);
}

uint64_t SlotStreamLink::ToNetworkTime(TimeUs aLocalTime) const {
  const TimeUs network = mDiscipline.IsSynchronised() ? mDiscipline.NetworkTime(aLocalTime) : aLocalTime;
  return static_cast<uint64_t>(network < 0 ? 0 : network);
}

bool SlotStreamLink::LocalTimeAt(uint64_t aNetworkTime, TimeUs& aLocalTime) const {
  if (!mDiscipline.IsSynchronised()) return false;
  const TimeUs target = static_cast<TimeUs>(aNetworkTime);
  // network - local changes by the fitted rate (a crystal's error, far
  // below 1e-3) across the correction, so each step shrinks the error by
  // that factor: three reach the microsecond from any offset.
  TimeUs local = target;
  for (int i = 0; i < 3; ++i) local += target - mDiscipline.NetworkTime(local);
  // The first microsecond whose (rounded) network time has reached it.
  while (mDiscipline.NetworkTime(local) < target) ++local;
  while (mDiscipline.NetworkTime(local - 1) >= target) --local;
  aLocalTime = local;
  return true;
}

}  // namespace bsn::node
