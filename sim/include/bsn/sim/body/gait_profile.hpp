// Sagittal joint angles of normal walking over one gait cycle (0 = heel
// strike of that leg, 1 = its next heel strike), as periodic C1 curves
// (Catmull-Rom) through the key events of the published normative curves:
//
//   J. Perry and J. M. Burnfield, "Gait Analysis: Normal and Pathological
//   Function", 2nd ed., SLACK, 2010, ch. 4 (ankle), 5 (knee), 6 (hip);
//   D. A. Winter, "The Biomechanics and Motor Control of Human Gait",
//   2nd ed., University of Waterloo Press, 1991 (normal cadence ensemble).
//
// Knee: ~5 deg flexed at initial contact, ~18 deg at the loading-response
// peak (~15 %), near extension ~3 deg in terminal stance (~40 %), ~40 deg at
// toe-off (~62 %), peak ~60 deg in initial swing (~73 %), extended again
// before the next contact. Hip (flexion +): ~30 deg at contact, peak
// extension ~-10 deg at ~50 %, ~0 deg at toe-off, peak flexion ~35 deg in
// terminal swing (~85 %). Ankle (dorsiflexion +): 0 at contact, ~-5 deg
// plantarflexion by ~7 %, peak dorsiflexion ~10 deg at ~45 %, ~-15 deg at
// toe-off (~62 %), back to ~0 in swing. The key values are the textbooks'
// rounded figures, not a digitised data set; between them the curve is an
// interpolation.
#pragma once

#include <vector>

namespace bsn::sim {

class JointAngleProfile {
 public:
  struct KeyPoint {
    double phase;     // 0..1 of the gait cycle
    double angleDeg;
  };
  // aPoints sorted by phase in [0, 1); the curve wraps around at 1.
  explicit JointAngleProfile(std::vector<KeyPoint> aPoints);
  // Angle (deg) at any phase (wrapped into [0, 1)).
  double AngleDeg(double aPhase) const;
  double MinDeg() const;
  double MaxDeg() const;

 private:
  std::vector<KeyPoint> mPoints;
};

const JointAngleProfile& NormalHipFlexion();
const JointAngleProfile& NormalKneeFlexion();
const JointAngleProfile& NormalAnkleDorsiflexion();

// Arm swing in level walking, phase of the same-side leg (Perry & Burnfield
// 2010, ch. 8 "Arm"): each arm swings opposite to its leg through a total
// arc of ~30 deg; the shoulder is at its peak extension (~24 deg) at the
// same side's initial contact and flexes to ~6 deg at the opposite contact
// (50 %). The elbow flexes as the arm swings forward; its 20-40 deg range
// here is a rounded assumption in line with that chapter, not a data set.
const JointAngleProfile& WalkShoulderFlexion();
const JointAngleProfile& WalkElbowFlexion();

// Stair ascent, one gait cycle = two stairs (0 = foot contact on the next
// stair, stance until ~62 %): rounded key values after
//   B. J. McFadyen and D. A. Winter, "An integrated biomechanical analysis
//   of normal stair ascent and descent", J. Biomech. 21(9):733-744, 1988;
//   E. Protopapadaki et al., "Hip, knee, ankle kinematics and kinetics
//   during stair ascent and descent in healthy young individuals", Clin.
//   Biomech. 22(2):203-210, 2007.
// Hip ~60 deg flexed at contact, extending to ~10 deg at the end of stance,
// ~65 deg peak in swing; knee ~60 deg at contact, ~10 deg at ~45 %, peak
// ~90 deg in swing (~75 %); ankle ~15 deg dorsiflexion early in stance,
// ~-15 deg at push-off, ~10 deg dorsiflexed in swing to clear the nosing.
const JointAngleProfile& StairHipFlexion();
const JointAngleProfile& StairKneeFlexion();
const JointAngleProfile& StairAnkleDorsiflexion();

}  // namespace bsn::sim
