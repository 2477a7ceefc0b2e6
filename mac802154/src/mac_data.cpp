// MCPS-DATA.request (7.1.1.1): builds the data frame and sends it direct
// (CSMA-CA, optional ACK) or holds it for indirect delivery.
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

Status Mac::McpsDataRequest(const ::bsn::mac::McpsDataRequest& aRequest) {
  if (aRequest.srcAddrMode == AddressMode::kShort && mPib.shortAddress >= kShortAddressUseExtended) {
    return Status::kInvalidAddress;
  }
  if (aRequest.srcAddrMode == AddressMode::kNone && aRequest.dst.IsNone()) return Status::kInvalidAddress;
  if (aRequest.indirect && (!mPib.coordinator || aRequest.dst.IsNone())) return Status::kInvalidParameter;
  if (mScanning) return Status::kScanInProgress;

  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kData);
  frame.dst = aRequest.dst;
  frame.dstPanId = aRequest.dstPanId;
  frame.src = OwnAddress(aRequest.srcAddrMode);
  frame.srcPanId = mPib.panId;
  frame.panIdCompression = !frame.dst.IsNone() && !frame.src.IsNone() && aRequest.dstPanId == mPib.panId;
  frame.ackRequest = aRequest.ackTx && !frame.dst.IsNone() && !frame.dst.IsBroadcast();
  frame.payload = aRequest.msdu;
  if (CalculateFrameLength(frame) > kMaxPsduLength) return Status::kFrameTooLong;
  if (aRequest.gts) return McpsDataInGts(frame, aRequest);  // mac_gts.cpp

  if (aRequest.indirect) {
    frame.sequence = 0;  // assigned when the device polls
    uint8_t psdu[kMaxPsduLength];
    ByteWriter writer(psdu, sizeof(psdu));
    if (WriteFrame(frame, writer) != Error::kNone) return Status::kInvalidParameter;
    if (mIndirect.Add(frame.dst, mScheduler.Now() + mPib.TransactionPersistenceUs(), TransactionKind::kData,
                      aRequest.msduHandle, writer.Written()) != Error::kNone) {
      return Status::kTransactionOverflow;
    }
    ScheduleIndirectExpiry();
    return Status::kSuccess;
  }
  frame.sequence = NextDsn();
  const Error error = EnqueueFrame(frame, TxPurpose::kData, aRequest.msduHandle, -1,
                                   mFrameSecurity != nullptr ? &aRequest.security : nullptr);
  if (error == Error::kNoBufs) return Status::kTransactionOverflow;
  if (error == Error::kSecurity) return mLastSecurityStatus;
  if (error != Error::kNone) return Status::kInvalidParameter;
  return Status::kSuccess;
}

}  // namespace bsn::mac
