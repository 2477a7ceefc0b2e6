// Every frame put on the simulated air (start, end, octets), for timing and
// content checks in the MAC tests (tests/mac, tests/mac_beacon and the tests
// that reuse their harnesses).
#pragma once

#include <cstdint>
#include <vector>

#include "bsn/mac/frame.hpp"
#include "bsn/phy/medium.hpp"

namespace bsn::mac::test {

struct AirLog : phy::MediumObserver {
  struct Tx {
    uint32_t node;
    TimeUs start;
    TimeUs end;
    std::vector<uint8_t> psdu;
  };
  std::vector<Tx> frames;
  void HandleTxEnd(const phy::TxTrace& aTx, bool aAborted) override {
    if (!aTx.isFrame || aAborted) return;
    frames.push_back({aTx.node, aTx.start, aTx.end, std::vector<uint8_t>(aTx.psdu, aTx.psdu + aTx.length)});
  }
  // Frames of one type (beacon, data, ACK, command) in air order.
  std::vector<Tx> OfType(FrameType aType) const {
    std::vector<Tx> out;
    for (const Tx& tx : frames) {
      if (!tx.psdu.empty() && (tx.psdu[0] & 7) == static_cast<uint8_t>(aType)) out.push_back(tx);
    }
    return out;
  }
};

}  // namespace bsn::mac::test
