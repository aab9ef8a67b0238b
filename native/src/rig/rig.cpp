#include "poise/rig/rig.h"

#include <cmath>

namespace poise {
namespace {

struct JointInfo {
  const char* name;
  int parent;
  int tail_child;
  int mirror;
  double mass;
};

// One table, in rig order; the tests check parent < joint and the masses.
constexpr JointInfo kJoints[kRigJointCount] = {
    {"Hips", -1, kSpine, kHips, 10.0},
    {"Spine", kHips, kHead, kSpine, 20.0},
    {"Head", kSpine, -1, kHead, 5.0},
    {"LeftArm", kSpine, kLeftForeArm, kRightArm, 2.0},
    {"LeftForeArm", kLeftArm, kLeftHand, kRightForeArm, 1.5},
    {"LeftHand", kLeftForeArm, -1, kRightHand, 0.5},
    {"RightArm", kSpine, kRightForeArm, kLeftArm, 2.0},
    {"RightForeArm", kRightArm, kRightHand, kLeftForeArm, 1.5},
    {"RightHand", kRightForeArm, -1, kLeftHand, 0.5},
    {"LeftUpLeg", kHips, kLeftLeg, kRightUpLeg, 5.0},
    {"LeftLeg", kLeftUpLeg, kLeftFoot, kRightLeg, 4.0},
    {"LeftFoot", kLeftLeg, -1, kRightFoot, 0.5},
    {"RightUpLeg", kHips, kRightLeg, kLeftUpLeg, 5.0},
    {"RightLeg", kRightUpLeg, kRightFoot, kLeftLeg, 4.0},
    {"RightFoot", kRightLeg, -1, kLeftFoot, 0.5},
};

}  // namespace

const char* RigJointName(int joint) { return kJoints[joint].name; }

int FindRigJoint(std::string_view name) {
  for (int j = 0; j < kRigJointCount; ++j) {
    if (name == kJoints[j].name) return j;
  }
  return -1;
}

int RigParent(int joint) { return kJoints[joint].parent; }
int RigTailChild(int joint) { return kJoints[joint].tail_child; }
int RigMirror(int joint) { return kJoints[joint].mirror; }
double RigMass(int joint) { return kJoints[joint].mass; }

double RigTotalMass() {
  double total = 0;
  for (const JointInfo& info : kJoints) total += info.mass;
  return total;
}

RigSkeleton::RigSkeleton() {
  offsets.fill(Eigen::Vector3d::Zero());
  end_offsets.fill(Eigen::Vector3d::Zero());
}

Eigen::Vector3d RigSkeleton::TailOffset(int joint) const {
  const int child = RigTailChild(joint);
  return child >= 0 ? offsets[child] : end_offsets[joint];
}

double RigSkeleton::BoneLength(int joint) const { return TailOffset(joint).norm(); }

bool RigSkeleton::IsFinite() const {
  for (int j = 0; j < kRigJointCount; ++j) {
    if (!offsets[j].allFinite() || !end_offsets[j].allFinite()) return false;
  }
  return true;
}

RigSkeleton DefaultRigSkeleton() {
  // Proportions of an average adult (about 1.75 m), T-pose, facing -Y.
  RigSkeleton s;
  s.offsets[kHips] = {0, 0, 0.95};
  s.offsets[kSpine] = {0, 0, 0.10};
  s.offsets[kHead] = {0, 0, 0.50};
  s.end_offsets[kHead] = {0, 0, 0.22};
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;  // left is +X
    const int arm = side == 0 ? kLeftArm : kRightArm;
    s.offsets[arm] = {0.17 * x, 0, 0.42};
    s.offsets[arm + 1] = {0.28 * x, 0, 0};
    s.offsets[arm + 2] = {0.26 * x, 0, 0};
    s.end_offsets[arm + 2] = {0.18 * x, 0, 0};
    const int leg = side == 0 ? kLeftUpLeg : kRightUpLeg;
    s.offsets[leg] = {0.09 * x, 0, -0.07};
    s.offsets[leg + 1] = {0, 0, -0.42};
    s.offsets[leg + 2] = {0, 0, -0.40};
    s.end_offsets[leg + 2] = {0, -0.17, -0.06};
  }
  return s;
}

RigPose::RigPose() { local_rotations.fill(Eigen::Quaterniond::Identity()); }

}  // namespace poise
