// The board of a simulated node: no LED, a reboot is only counted, a fixed
// battery voltage (a full Li-ion cell under load).
#pragma once

#include <cstdint>

#include "bsn/node/app/node_interfaces.hpp"

namespace bsn::sim {

class SimBoard final : public node::NodeBoard {
 public:
  void SetLed(bool) override {}
  void Reboot() override { ++mReboots; }
  uint16_t GetBatteryMv() const override { return 3900; }
  uint32_t mReboots = 0;
};

}  // namespace bsn::sim
