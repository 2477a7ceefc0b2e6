// The receive path, as named steps: the header pre-filter, parse (FCS and
// structure), promiscuous hand-off, ACK matching, filtering (7.5.6.2),
// acknowledgment (7.5.6.4), duplicate rejection, then dispatch by frame type.
#include "bsn/mac/mac.hpp"

#include "bsn/stack/byte_reader.hpp"
#include "bsn/stack/crc16.hpp"

namespace bsn::mac {

namespace {

// Frame control subfields the pre-filter reads (Figure 42).
constexpr uint16_t kFcTypeMask = 0x0007;
constexpr uint16_t kFcSecurity = 1u << 3;
constexpr uint16_t kFcPending = 1u << 4;
constexpr uint16_t kFcPanIdCompression = 1u << 6;
constexpr uint8_t kReservedAddressMode = 1;

// The MHR up to the destination address, read without decoding the frame.
struct RxHeader {
  FrameType type;
  bool securityEnabled;
  bool framePending;
  FrameVersion version;
  uint8_t sequence;
  bool hasDstPanId;
  PanId dstPanId;
  MacAddress dst;
  uint8_t headerLength;  // MHR octets before any auxiliary security header
};

uint16_t ReadLe16(const uint8_t* aBytes) { return static_cast<uint16_t>(aBytes[0] | (aBytes[1] << 8)); }

// true only for the plain cases the pre-filter decides: a 2003/2006 data,
// command or ACK frame with valid addressing modes and a whole MHR before
// the FCS. Everything else (beacons, 2015 frames, reserved values, short
// frames) is left to ParseFrame, which names the fault.
bool PeekRxHeader(const phy::RxFrame& aRx, RxHeader& aHeader) {
  if (aRx.length < kFrameControlLength + kSequenceLength + kFcsLength || aRx.length > kMaxPsduLength) return false;
  const uint8_t* psdu = aRx.psdu;
  const uint16_t fc = ReadLe16(psdu);
  const uint8_t type = fc & kFcTypeMask;
  const uint8_t version = (fc >> 12) & 0x3;
  const uint8_t dstMode = (fc >> 10) & 0x3;
  const uint8_t srcMode = (fc >> 14) & 0x3;
  if (type == static_cast<uint8_t>(FrameType::kBeacon) || type > static_cast<uint8_t>(FrameType::kCommand)) return false;
  if (version > static_cast<uint8_t>(FrameVersion::k2006)) return false;
  if (dstMode == kReservedAddressMode || srcMode == kReservedAddressMode) return false;
  // PAN ID presence in a 2003/2006 frame (7.2.1.1.5, the 2006 table of
  // LookupPanIdPresence): compression needs both addresses and drops the
  // source PAN ID.
  const bool compression = fc & kFcPanIdCompression;
  const bool hasDst = dstMode != 0;
  const bool hasSrc = srcMode != 0;
  if (compression && !(hasDst && hasSrc)) return false;
  const size_t headerLength = kFrameControlLength + kSequenceLength +
                              (hasDst ? 2u + AddressLength(static_cast<AddressMode>(dstMode)) : 0u) +
                              (hasSrc && !compression ? 2u : 0u) + AddressLength(static_cast<AddressMode>(srcMode));
  if (headerLength + kFcsLength > aRx.length) return false;
  aHeader.type = static_cast<FrameType>(type);
  aHeader.securityEnabled = fc & kFcSecurity;
  aHeader.framePending = fc & kFcPending;
  aHeader.version = static_cast<FrameVersion>(version);
  aHeader.sequence = psdu[kFrameControlLength];
  aHeader.headerLength = static_cast<uint8_t>(headerLength);
  aHeader.hasDstPanId = hasDst;
  const uint8_t* field = psdu + kFrameControlLength + kSequenceLength;
  aHeader.dstPanId = hasDst ? ReadLe16(field) : 0;
  field += 2;
  aHeader.dst.mode = static_cast<AddressMode>(dstMode);
  if (aHeader.dst.IsShort()) aHeader.dst.shortAddress = ReadLe16(field);
  if (aHeader.dst.IsExtended()) {
    ExtendedAddress address = 0;
    for (int i = 7; i >= 0; --i) address = address << 8 | field[i];
    aHeader.dst.extendedAddress = address;
  }
  return true;
}

// The radio's hardware check where it made one (phy::RxFcs), else ours.
bool FcsOk(const phy::RxFrame& aRx) {
  if (aRx.fcs != phy::RxFcs::kUnknown) return aRx.fcs == phy::RxFcs::kValid;
  const size_t bodyLength = aRx.length - kFcsLength;
  return Crc16Itu(aRx.psdu, bodyLength) == ReadLe16(aRx.psdu + bodyLength);
}

// Whether ParseFrame could still find a fault after the MHR of a frame with
// a good FCS: never for an open data frame; for a secured one only in the
// auxiliary security header or a MIC longer than what is left. Commands
// (their fields) are not judged here.
bool BodyCannotFault(const phy::RxFrame& aRx, const RxHeader& aHeader) {
  if (aHeader.type != FrameType::kData) return false;
  if (!aHeader.securityEnabled) return true;
  if (aHeader.version == FrameVersion::k2003) return false;
  ByteReader reader(aRx.psdu + aHeader.headerLength, aRx.length - kFcsLength - aHeader.headerLength);
  SecurityHeader security;
  if (ParseSecurityHeader(reader, security) != Error::kNone) return false;
  return reader.Remaining() >= MicLength(security.level);
}

}  // namespace

// Third-level filtering on the header octets alone, as a radio does before
// it decodes anything (7.5.6.2): in a star every device hears every other
// device's data frame and every ACK, and fully decoding each was about a
// quarter of a simulation's instructions. Only the plain cases are decided
// here, each counted exactly as the full path counts it (a bad FCS first,
// then the ACK rule or filtering); frames for us, and everything in
// promiscuous mode, during a scan or while tracking beacons, take the full
// path. true: the frame was handled.
bool Mac::PreFilterRx(const phy::RxFrame& aRx) {
  if (mPib.promiscuousMode || mScanning || mTracker.IsTracking()) return false;
  RxHeader header;
  if (!PeekRxHeader(aRx, header)) return false;
  if (header.type == FrameType::kAck) {
    // An ACK is the 3-octet MHR and the FCS (Figure 53); anything else goes to the parser.
    if (aRx.length != kAckPsduLength || header.securityEnabled || !header.dst.IsNone()) return false;
    if (header.headerLength != kFrameControlLength + kSequenceLength) return false;
    if (!FcsOk(aRx)) {
      ++mCounters.rxFcsErrors;
      return true;
    }
    ++mCounters.rxAcks;
    if (mTxState == TxState::kWaitAck && header.sequence == mCurrent.sequence) {
      FinishCurrent(Status::kSuccess, header.framePending);
    }
    return true;
  }
  if (header.dst.IsNone() || AcceptsDestination(header.hasDstPanId, header.dstPanId, header.dst)) return false;
  if (!FcsOk(aRx)) {
    ++mCounters.rxFcsErrors;
    return true;
  }
  if (!BodyCannotFault(aRx, header)) return false;  // ParseFrame names the fault (or filters it)
  ++mCounters.rxFiltered;
  return true;
}

void Mac::HandleRxDone(const phy::RxFrame& aRx) {
  // Slot frames of a streaming schedule are its own (group ACK, no per-frame ACK).
  if (mScheduleClient != nullptr && mScheduleClient->HandleScheduleRxFrame(aRx)) return;
  // The ACK of a frame sent in a GTS (mac_gts.cpp).
  if (mGts.HandleRxFrame(aRx)) {
    ++mCounters.rxAcks;
    return;
  }
  if (PreFilterRx(aRx)) return;
  // ParseFrame reports a bad FCS before any structural fault: the radio's
  // word spares it the CRC.
  if (aRx.fcs == phy::RxFcs::kInvalid) {
    ++mCounters.rxFcsErrors;
    return;
  }
  Frame frame;
  const ByteView psdu(aRx.psdu, aRx.length);
  const Error error =
      aRx.fcs == phy::RxFcs::kValid ? ParseFrameWithCheckedFcs(psdu, frame) : ParseFrame(psdu, frame);
  if (error == Error::kBadFcs) {
    ++mCounters.rxFcsErrors;
    return;
  }
  if (error != Error::kNone) {
    ++mCounters.rxMalformed;
    return;
  }
  // A device following a beacon: the tracker sees the beacon first (timing,
  // loss, resync); it still goes up as MLME-BEACON-NOTIFY below.
  if (mTracker.IsTracking()) (void)mTracker.HandleRxFrame(aRx);
  if (mPib.promiscuousMode) {
    // Sniffing: every good frame goes up as it is, nothing is acknowledged (7.5.6.5).
    ++mCounters.rxFrames;
    const McpsDataIndication indication{frame.EffectiveSrcPanId(), frame.src, frame.dstPanId, frame.dst,
                                        frame.macPayload, aRx.lqi, aRx.rssiDbm, frame.sequence, aRx.sfdTime};
    mUpper.HandleMcpsDataIndication(indication);
    return;
  }
  if (frame.IsAck()) {
    ++mCounters.rxAcks;
    if (mTxState == TxState::kWaitAck && frame.sequence == mCurrent.sequence) {
      FinishCurrent(Status::kSuccess, frame.framePending);
    }
    return;
  }
  if (!PassesFilter(frame)) {
    ++mCounters.rxFiltered;
    return;
  }
  ++mCounters.rxFrames;
  // A frame without a destination got here only at the PAN coordinator
  // (PassesFilter), to which it is addressed (GTS request, 7.3.9.1).
  if (frame.ackRequest && !frame.dst.IsBroadcast() && (!frame.dst.IsNone() || mPib.panCoordinator)) SendAck(frame);
  // Security step (mac_security_step.cpp): before duplicate rejection, so a
  // forged sequence number cannot suppress the real sender's next frame.
  uint8_t plain[kMaxPsduLength];
  if (!UnsecureRxFrame(aRx, plain, frame)) return;
  // Frames without a source address (beacon requests) cannot be told apart
  // by source, so only addressed senders are checked for duplicates.
  if ((frame.IsData() || frame.IsCommand()) && !frame.src.IsNone() &&
      mDuplicates.IsDuplicate(frame.src, frame.sequence)) {
    ++mCounters.rxDuplicates;  // acknowledged again above, not delivered twice
    return;
  }
  if (frame.IsBeacon()) {
    HandleBeaconFrame(frame, aRx);
  } else if (frame.IsData()) {
    HandleDataFrame(frame, aRx);
  } else if (frame.IsCommand()) {
    HandleCommandFrame(frame, aRx);
  }
}

// Third-level filtering (7.5.6.2).
bool Mac::PassesFilter(const Frame& aFrame) const {
  if (mScanning && mScan.type != ScanType::kOrphan) {
    // During an ED/active scan only beacons are of interest (7.5.2.1.2).
    return aFrame.IsBeacon();
  }
  if (aFrame.IsBeacon()) {
    // A beacon's source PAN must be ours unless we have none yet.
    return mPib.panId == kBroadcastPanId || aFrame.srcPanId == mPib.panId;
  }
  // No destination: only a PAN coordinator accepts, from its own PAN.
  if (aFrame.dst.IsNone()) return mPib.panCoordinator && aFrame.EffectiveSrcPanId() == mPib.panId;
  return AcceptsDestination(aFrame.hasDstPanId, aFrame.dstPanId, aFrame.dst);
}

// The destination PAN and address rules of 7.5.6.2 (dst mode short or extended).
bool Mac::AcceptsDestination(bool aHasDstPanId, PanId aDstPanId, const MacAddress& aDst) const {
  if (aHasDstPanId && aDstPanId != kBroadcastPanId && aDstPanId != mPib.panId) return false;
  if (aDst.IsShort()) return aDst.shortAddress == kBroadcastShortAddress || aDst.shortAddress == mPib.shortAddress;
  return aDst.extendedAddress == mExtendedAddress;
}

// The ACK goes out from here: the radio starts it one aTurnaroundTime after
// the received frame ended (radio.hpp), which is the timing 7.5.6.4.2 asks.
// Frame pending tells a polling device that a transaction waits (7.5.6.3).
void Mac::SendAck(const Frame& aFrame) {
  const bool isDataRequest = aFrame.IsCommand() && aFrame.command.id == CommandId::kDataRequest;
  const bool pending = isDataRequest && mIndirect.FindFirst(aFrame.src) >= 0;
  ByteWriter writer(mAckPsdu, sizeof(mAckPsdu));
  if (WriteAck(aFrame.sequence, pending, writer) != Error::kNone) return;
  if (mRadioOp != RadioOp::kNone) return;  // mid-CCA or transmitting: the sender will retry
  if (mRadio.Transmit(mAckPsdu, static_cast<uint8_t>(writer.Length())) != Error::kNone) return;
  mRadioOp = RadioOp::kAck;
  ++mCounters.txFrames;
  ++mCounters.txAcks;
}

void Mac::HandleDataFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  const McpsDataIndication indication{aFrame.EffectiveSrcPanId(), aFrame.src, aFrame.dstPanId, aFrame.dst,
                                      aFrame.payload, aRx.lqi, aRx.rssiDbm, aFrame.sequence, aRx.sfdTime};
  NoteGtsUse(aFrame, aRx);
  mUpper.HandleMcpsDataIndication(indication);
  if (mPollState == PollState::kWaitFrame) FinishPoll(Status::kSuccess);
}

void Mac::HandleBeaconFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  PanDescriptor pan;
  pan.coordAddress = aFrame.src;
  pan.coordPanId = aFrame.srcPanId;
  pan.logicalChannel = aRx.channel;
  pan.superframe = aFrame.beacon.superframe;
  pan.gtsPermit = aFrame.beacon.gtsPermit;
  pan.linkQuality = aRx.lqi;
  pan.rssiDbm = aRx.rssiDbm;
  pan.timestamp = aRx.sfdTime;
  if (mScanning && mScan.type == ScanType::kActive) {
    // One descriptor per (PAN, coordinator); the list is bounded.
    bool known = false;
    for (uint8_t i = 0; i < mScan.resultListSize; ++i) {
      const PanDescriptor& d = mScan.panDescriptors[i];
      if (d.coordPanId == pan.coordPanId && d.coordAddress == pan.coordAddress && d.logicalChannel == pan.logicalChannel) {
        known = true;
      }
    }
    if (!known && mScan.resultListSize < kMaxPanDescriptors) mScan.panDescriptors[mScan.resultListSize++] = pan;
  }
  mUpper.HandleMlmeBeaconNotifyIndication(pan, aFrame.payload);
}

void Mac::HandleCommandFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  (void)aRx;
  switch (aFrame.command.id) {
    case CommandId::kBeaconRequest:
      // A beacon-enabled coordinator keeps to its periodic beacons (7.5.2.1.2).
      if (mPib.coordinator && !mBeaconTx.IsRunning()) SendBeacon();
      break;
    case CommandId::kAssociationRequest: HandleAssociationRequestFrame(aFrame); break;
    case CommandId::kAssociationResponse: HandleAssociationResponseFrame(aFrame); break;
    case CommandId::kDisassociationNotification: HandleDisassociationFrame(aFrame); break;
    case CommandId::kDataRequest: HandleDataRequestFrame(aFrame); break;
    case CommandId::kOrphanNotification:
      if (mPib.panCoordinator && aFrame.src.IsExtended()) mUpper.HandleMlmeOrphanIndication(aFrame.src.extendedAddress);
      break;
    case CommandId::kCoordinatorRealignment: HandleRealignmentForScan(aFrame); break;
    case CommandId::kGtsRequest: HandleGtsRequestFrame(aFrame); break;
    case CommandId::kPanIdConflictNotification:
      break;  // not implemented
  }
}

// A beacon in answer to a beacon request (7.5.2.1.2): nonbeacon
// superframe (BO = SO = 15), sent with CSMA-CA, no ACK.
void Mac::SendBeacon() {
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kBeacon);
  frame.sequence = mPib.bsn++;
  frame.src = OwnAddress(PreferredSourceMode());
  frame.srcPanId = mPib.panId;
  frame.beacon.superframe.beaconOrder = 15;
  frame.beacon.superframe.superframeOrder = 15;
  frame.beacon.superframe.finalCapSlot = 15;
  frame.beacon.superframe.batteryLifeExtension = mPib.battLifeExt;
  frame.beacon.superframe.panCoordinator = mPib.panCoordinator;
  frame.beacon.superframe.associationPermit = mPib.associationPermit;
  frame.payload = ByteView(mPib.beaconPayload, mPib.beaconPayloadLength);
  IgnoreError(EnqueueFrame(frame, TxPurpose::kBeacon, 0));
}

}  // namespace bsn::mac
