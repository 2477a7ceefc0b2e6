// The Radio interface: the only porting seam. A real transceiver driver (or
// the simulator's SimRadio) implements it and nothing else. Shaped after
// Zephyr's ieee802154_radio.h and Linux's mac802154 ops.
//
// Context: every call is made from scheduler context, never blocks, and
// completes later through the RadioObserver (also called from scheduler
// context). One operation (Transmit, Cca or EnergyDetect) is in flight at a
// time; a second one while busy returns kBusy.
// Buffers: Transmit copies the PSDU before returning; the PSDU in an
// RxFrame is valid only during HandleRxDone.
#pragma once

#include <cstdint>

#include "bsn/phy/phy_constants.hpp"
#include "bsn/stack/error.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::phy {

// Capability bits. The simplest radio sets none; the MAC then supplies soft
// ACK wait, CSMA-CA and retries itself (the Linux rule).
enum RadioCaps : uint32_t {
  kCapNone = 0,
  kCapAutoAck = 1u << 0,      // Sends ACKs in hardware.
  kCapCsma = 1u << 1,         // Does CSMA-CA in hardware.
  kCapTxRetries = 1u << 2,    // Retransmits in hardware.
  kCapTxSecurity = 1u << 3,   // Applies CCM* in hardware.
};

// The FCS check as the radio reports it: most transceivers check the
// CRC-16 in hardware and flag the frame (CC2420, AT86RF2xx, MC1322x).
enum class RxFcs : uint8_t {
  kUnknown,  // Not checked by the radio: the MAC computes it.
  kValid,    // The last two octets are the CRC-16 of the others.
  kInvalid,
};

struct RxFrame {
  const uint8_t* psdu;   // Whole PSDU as received, FCS included (it may be corrupt).
  uint8_t length;        // PSDU octets, 1..127.
  int8_t rssiDbm;        // Received signal strength over the frame.
  uint8_t lqi;           // 0-255, monotone in SINR (mapping documented by the implementation).
  TimeUs sfdTime;        // Time the SFD ended (start of PHR), receiver's clock.
  uint8_t channel;
  RxFcs fcs = RxFcs::kUnknown;
};

class RadioObserver {
 protected:
  ~RadioObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // A Transmit finished: kNone when the last bit left the antenna (aSfdTime is
  // when its SFD went out); kAbort if Sleep or SetChannel interrupted it.
  virtual void HandleTxDone(Error aStatus, TimeUs aSfdTime) = 0;
  // A frame was received while the receiver was on.
  virtual void HandleRxDone(const RxFrame& aFrame) = 0;
  // Cca finished: aClear is true if the energy stayed below the threshold.
  virtual void HandleCcaDone(bool aClear) = 0;
  // EnergyDetect finished with the peak energy (dBm) on the channel.
  virtual void HandleEnergyDetectDone(int8_t aMaxEnergyDbm) = 0;
};

class Radio {
 protected:
  ~Radio() = default;  // never deleted through the interface: no heap in the core

 public:

  virtual void SetObserver(RadioObserver* aObserver) = 0;
  virtual uint32_t GetCaps() const = 0;

  // kInvalidArgs: channel outside 11..26. Interrupts an operation in flight.
  virtual Error SetChannel(uint8_t aChannel) = 0;
  virtual uint8_t GetChannel() const = 0;
  // Nearest supported power is used. kInvalidArgs: outside the radio's range.
  virtual Error SetTxPower(int8_t aPowerDbm) = 0;
  // CCA mode 1 (energy above threshold, 802.15.4-2006 6.9.9) threshold in dBm.
  virtual Error SetCcaThreshold(int8_t aThresholdDbm) = 0;

  // Receiver on (idle listening). kInvalidState: while transmitting.
  virtual Error Receive() = 0;
  // Receiver and transmitter off; aborts any operation in flight.
  virtual Error Sleep() = 0;
  virtual bool IsReceiving() const = 0;

  // Sends aLength (1..127) octets, FCS included as the last two, as given.
  // The SHR starts one aTurnaroundTime after the call (RX-to-TX turnaround,
  // 802.15.4-2006 6.9.1), so an ACK sent from HandleRxDone goes on air
  // exactly one turnaround after the received frame's end.
  // kInvalidArgs: aLength is 0 or over 127. kBusy: an operation is in flight.
  // After TxDone the receiver is on again if it was on before.
  virtual Error Transmit(const uint8_t* aPsdu, uint8_t aLength) = 0;
  // Clear channel assessment over 8 symbols. kBusy: an operation is in flight.
  virtual Error Cca() = 0;
  // Energy detection for aDurationUs (>= 128 µs). kBusy: an operation is in flight.
  virtual Error EnergyDetect(TimeUs aDurationUs) = 0;
};

}  // namespace bsn::phy
