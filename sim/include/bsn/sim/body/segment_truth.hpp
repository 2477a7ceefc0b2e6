// The true motion of a sensor strapped to one body segment, as a node's
// TruthProvider: what the simulated sensors of that node measure. For
// benches and tools that drive a NodeApp from the body model without a
// whole network (BodyNetwork has its own, with a standing start).
#pragma once

#include "bsn/node/app/simulated_sensor_source.hpp"
#include "bsn/sim/body/body_model.hpp"

namespace bsn::sim {

class SegmentSensorTruth final : public node::TruthProvider {
 public:
  SegmentSensorTruth(const BodyModel& aBody, Segment aSegment) : mBody(aBody) { mPlacement.segment = aSegment; }
  node::TruthState GetTruth(TimeUs aTime) const override {
    return mBody.SensorTruth(mPlacement, static_cast<double>(aTime) * 1e-6);
  }

 private:
  const BodyModel& mBody;
  Placement mPlacement;
};

}  // namespace bsn::sim
