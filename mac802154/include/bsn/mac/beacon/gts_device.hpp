// The device side of GTSs (802.15.4-2006 7.5.7.1, 7.5.7.3, MLME-GTS):
// a GTS request command sent in the CAP, the confirm from the descriptor in
// a following beacon (or NO_DATA after aGTSDescPersistenceTime beacons
// without one), and transmission of queued frames inside the device's
// transmit GTS only: the first SHR on the GTS start, frames back to back
// with their IFS, none whose transaction would not end one IFS before the
// GTS ends. A frame that requests an ACK waits macAckWaitDuration for it
// (the coordinator sends it aTurnaroundTime after the frame in the CFP,
// 7.5.6.4.2) and is sent again, up to macMaxFrameRetries times, in this GTS
// while the transaction still fits, else in the next. A receive GTS opens a
// receive window (WantsReceiver) from its first slot to its end.
//
// The PAN coordinator's Mac uses the same transmitter for the other
// direction: ServeWindow gives it the receive GTS of the device its head
// frame is for, and frames go only in their own device's window.
#pragma once

#include <cstdint>

#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/gts_manager.hpp"
#include "bsn/mac/beacon/slotted_csma_ca.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

class GtsDeviceObserver {
 protected:
  ~GtsDeviceObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // MLME-GTS.confirm: kSuccess, kDenied, or kNoData (no descriptor came).
  virtual void HandleGtsConfirm(const GtsCharacteristics& aCharacteristics, Status aStatus) = 0;
  // MLME-GTS.indication on the device: the coordinator removed the GTS.
  virtual void HandleGtsDeallocated(bool aReceiveOnly) = 0;
  // A queued frame is done: kSuccess (sent, or acknowledged when it asked
  // for an ACK) or kNoAck after macMaxFrameRetries retries.
  virtual void HandleGtsFrameDone(uint8_t aHandle, Status aStatus, TimeUs aSfdTime, uint8_t aRetries) {
    (void)aHandle, (void)aStatus, (void)aSfdTime, (void)aRetries;
  }
  // The receive GTS opened or closed (the owner switches its receiver).
  virtual void HandleGtsReceiveWindow(bool aOpen) { (void)aOpen; }
};

struct GtsDeviceCounters {
  uint32_t sentInGts = 0;          // frames done: sent (no ACK requested) or acknowledged
  uint32_t deferredToNextGts = 0;  // Queue left over at the GTS end
  uint32_t retries = 0;            // transmissions again after no ACK came
  uint32_t noAck = 0;              // frames dropped after macMaxFrameRetries retries
};

class GtsDevice {
 public:
  static constexpr uint8_t kQueueCapacity = 4;

  GtsDevice(Scheduler& aScheduler, phy::Radio& aRadio, GtsDeviceObserver& aObserver);

  // MLME-GTS.request: the GTS request command goes out through aCsma in
  // the CAP. kInvalidState: not synchronised, no short address, a request
  // pending, or aCsma busy.
  [[nodiscard]] Error Request(const GtsCharacteristics& aCharacteristics, PanId aPanId, ShortAddress aOwnAddress,
                              uint8_t aSequence, SlottedCsmaTransmitter& aCsma, const SuperframeSync& aSync);

  // The request command went out some other way (the Mac's CAP access
  // with its ACK wait): from now on the beacons' descriptors for
  // aOwnAddress answer it. A deallocation ends the GTS at once (7.5.7.4).
  void ExpectAnswer(const GtsCharacteristics& aCharacteristics, ShortAddress aOwnAddress);
  bool IsRequestPending() const { return mPending; }

  // Queues a PSDU (FCS included) for the transmit GTS (on the coordinator:
  // for aWindowOwner's receive GTS). kNoBufs: queue full; kInvalidArgs: empty or
  // longer than a PSDU. aHandle comes back in HandleGtsFrameDone.
  [[nodiscard]] Error Queue(const uint8_t* aPsdu, uint8_t aLength, uint8_t aHandle = 0,
                            ShortAddress aWindowOwner = kAnyWindow);
  uint8_t Queued() const { return mQueueCount; }
  bool HasTransmitGts() const { return mTxGts.length > 0; }
  const GtsDescriptor& TransmitGts() const { return mTxGts; }
  bool HasReceiveGts() const { return mRxGts.length > 0; }
  const GtsDescriptor& ReceiveGts() const { return mRxGts; }
  // Drops both GTSs, a pending request and the queue (sync loss: a device
  // that lost the beacon loses its GTSs, 7.5.7.6), each queued frame
  // reported through HandleGtsFrameDone with aStatus.
  void Clear(Status aStatus);
  // The same without reports (MLME-RESET).
  void Reset();
  // Ends every queued frame with aStatus (the GTS they waited for is gone);
  // a frame on the air or waiting for its ACK is given up too.
  void FlushQueue(Status aStatus);
  // Ends the head frame with aStatus (coordinator: its device's receive GTS is gone).
  void DropFront(Status aStatus);

  // The coordinator side: send queued frames for aOwner between aStart and
  // aEnd (its receive GTS in this superframe). The window owner of the head
  // frame is FrontOwner() (kAnyWindow when the queue is empty).
  static constexpr ShortAddress kAnyWindow = 0xffff;
  void ServeWindow(TimeUs aStart, TimeUs aEnd, ShortAddress aOwner);
  ShortAddress FrontOwner() const { return mQueueCount > 0 ? mQueue[mQueueHead].windowOwner : kAnyWindow; }

  // The radio is this transmitter's (a frame on the air) / the receiver
  // must be on (waiting for an ACK, or inside the receive GTS).
  bool OwnsRadio() const { return mInFlight; }
  bool WantsReceiver() const { return mAwaitingAck || mInReceiveGts; }

  // macMaxFrameRetries for frames that request an ACK (default 3).
  void SetMaxFrameRetries(uint8_t aRetries) { mMaxRetries = aRetries; }

  // Forwarded by the owner for each tracked beacon, each TxDone and each
  // received frame (an ACK for the frame in flight ends its wait).
  void HandleBeacon(const TrackedBeacon& aBeacon, const SuperframeSync& aSync);
  void HandleTxDone(Error aStatus, TimeUs aSfdTime);
  // true: the frame was the ACK this transmitter waited for. Inline: the
  // Mac asks for every frame it hears, and mostly no ACK is awaited.
  bool HandleRxFrame(const phy::RxFrame& aFrame) { return mAwaitingAck && HandleAwaitedAck(aFrame); }
  const GtsDeviceCounters& Counters() const { return mCounters; }

 private:
  bool HandleAwaitedAck(const phy::RxFrame& aFrame);
  void HandleTimer();
  void HandleReceiveTimer();
  void ApplyDescriptor(const GtsDescriptor& aDescriptor, bool& aAnswered);
  void FinishHead(Status aStatus);
  void SendHeadOrStop();
  void PopHead();
  bool HeadWantsAck() const;

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  GtsDeviceObserver& mObserver;
  Timer mTimer;
  Timer mReceiveTimer;
  ShortAddress mOwnAddress = 0xffff;
  bool mPending = false;
  GtsCharacteristics mRequest;
  uint8_t mBeaconsWaited = 0;
  GtsDescriptor mTxGts;  // length 0: none
  GtsDescriptor mRxGts;  // length 0: none
  SuperframeSync mSync;
  TimeUs mGtsEnd = 0;
  ShortAddress mWindowOwner = kAnyWindow;  // whose GTS mGtsEnd closes
  TimeUs mReceiveEnd = 0;
  bool mInReceiveGts = false;
  TimeUs mLastSfdTime = 0;
  bool mInFlight = false;
  bool mAwaitingAck = false;
  uint8_t mMaxRetries = 3;
  struct Entry {
    uint8_t psdu[phy::kMaxPsduLength];
    uint8_t length;
    uint8_t retries;  // transmissions again after no ACK
    uint8_t handle;
    ShortAddress windowOwner;
  };
  Entry mQueue[kQueueCapacity];
  uint8_t mQueueHead = 0;
  uint8_t mQueueCount = 0;
  GtsDeviceCounters mCounters;
};

}  // namespace bsn::mac
