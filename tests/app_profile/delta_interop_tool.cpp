// Helper of delta_interop_test.py: runs the node's DeltaBatchEncoder over a
// deterministic tumbling motion (100 Hz, 20 s, with a few jumps that force
// early batch ends) and prints one line per batch:
//   <hex of the nanopb bytes> <q0 w x y z> <q1 ...> ...
// where q are the quaternions given to the encoder, 9 decimals.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bsn/app/delta_batch.hpp"

namespace {

using bsn::app::Quaternion;

Quaternion Motion(int aK) {
  const double t = aK * 0.01;
  // Rotation vector path: smooth, every axis, with a 180-degree swing.
  double rx = 1.5 * std::sin(0.9 * t), ry = 1.2 * std::sin(1.7 * t + 0.3), rz = 2.8 * std::sin(0.4 * t);
  if (aK % 397 == 0) rx += 2.0;  // a jump: a new batch must start
  const double angle = std::sqrt(rx * rx + ry * ry + rz * rz);
  const double s = angle > 0 ? std::sin(angle / 2) / angle : 0.5;
  return Quaternion{static_cast<float>(std::cos(angle / 2)), static_cast<float>(rx * s), static_cast<float>(ry * s),
                    static_cast<float>(rz * s)};
}

void Print(const bsn_OrientationDeltaBatch& aBatch, const std::vector<Quaternion>& aInputs) {
  uint8_t bytes[bsn::app::kMaxAppPayload];
  size_t length = 0;
  if (bsn::app::WriteMessage(aBatch, bsn::MutableByteView(bytes, sizeof(bytes)), length) != bsn::Error::kNone) {
    std::fprintf(stderr, "encode failed\n");
    std::exit(1);
  }
  for (size_t i = 0; i < length; ++i) std::printf("%02x", bytes[i]);
  for (const Quaternion& q : aInputs) std::printf(" %.9f %.9f %.9f %.9f", q.w, q.x, q.y, q.z);
  std::printf("\n");
}

}  // namespace

int main() {
  bsn::app::DeltaBatchEncoder encoder;
  std::vector<Quaternion> inputs;
  for (int k = 0; k < 2000; ++k) {
    const Quaternion q = Motion(k);
    if (encoder.IsEmpty()) encoder.Start(static_cast<uint32_t>(k), 10000, static_cast<uint32_t>(k) * 10000u);
    if (encoder.Append(q) == bsn::Error::kNoBufs) {
      encoder.SetFlags(1);
      Print(encoder.GetBatch(), inputs);
      inputs.clear();
      encoder.Start(static_cast<uint32_t>(k), 10000, static_cast<uint32_t>(k) * 10000u);
      if (encoder.Append(q) != bsn::Error::kNone) return 1;
    }
    inputs.push_back(q);
  }
  encoder.SetFlags(1);
  Print(encoder.GetBatch(), inputs);
  return 0;
}
