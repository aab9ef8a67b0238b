// The 15-joint rig's constant tables: hierarchy order, names, masses (Table 1
// of the paper), tails and mirror pairs. Expected values are written out here
// from the issue, not read back from rig.cpp.

#include "poise/rig/rig.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace poise {
namespace {

TEST(RigNames, UnknownAndNearMissNamesAreNotFound) {
  EXPECT_EQ(FindRigJoint(""), -1);
  EXPECT_EQ(FindRigJoint("hips"), -1);  // exact, case-sensitive
  EXPECT_EQ(FindRigJoint("Hips "), -1);
  EXPECT_EQ(FindRigJoint("LeftToeBase"), -1);
  EXPECT_EQ(FindRigJoint("mixamorig:Hips"), -1);
}

TEST(RigNames, EveryNameRoundTripsThroughFindRigJoint) {
  std::set<std::string> names;
  for (int j = 0; j < kRigJointCount; ++j) {
    ASSERT_NE(RigJointName(j), nullptr);
    names.insert(RigJointName(j));
    EXPECT_EQ(FindRigJoint(RigJointName(j)), j) << RigJointName(j);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kRigJointCount)) << "names must be distinct";
}

TEST(RigNames, MatchThePapersJointsInRigOrder) {
  const char* const expected[kRigJointCount] = {
      "Hips",     "Spine",    "Head",         "LeftArm",   "LeftForeArm",
      "LeftHand", "RightArm", "RightForeArm", "RightHand", "LeftUpLeg",
      "LeftLeg",  "LeftFoot", "RightUpLeg",   "RightLeg",  "RightFoot"};
  for (int j = 0; j < kRigJointCount; ++j) EXPECT_STREQ(RigJointName(j), expected[j]);
}

TEST(RigHierarchy, ParentsPrecedeChildrenAndHipsIsTheOnlyRoot) {
  EXPECT_EQ(RigParent(kHips), -1);
  for (int j = 1; j < kRigJointCount; ++j) {
    EXPECT_GE(RigParent(j), 0) << RigJointName(j);
    EXPECT_LT(RigParent(j), j) << RigJointName(j);
  }
}

TEST(RigHierarchy, IsTheIssuesTree) {
  EXPECT_EQ(RigParent(kSpine), kHips);
  EXPECT_EQ(RigParent(kHead), kSpine);
  EXPECT_EQ(RigParent(kLeftArm), kSpine);
  EXPECT_EQ(RigParent(kRightArm), kSpine);
  EXPECT_EQ(RigParent(kLeftForeArm), kLeftArm);
  EXPECT_EQ(RigParent(kLeftHand), kLeftForeArm);
  EXPECT_EQ(RigParent(kRightForeArm), kRightArm);
  EXPECT_EQ(RigParent(kRightHand), kRightForeArm);
  EXPECT_EQ(RigParent(kLeftUpLeg), kHips);
  EXPECT_EQ(RigParent(kRightUpLeg), kHips);
  EXPECT_EQ(RigParent(kLeftLeg), kLeftUpLeg);
  EXPECT_EQ(RigParent(kLeftFoot), kLeftLeg);
  EXPECT_EQ(RigParent(kRightLeg), kRightUpLeg);
  EXPECT_EQ(RigParent(kRightFoot), kRightLeg);
}

TEST(RigMasses, MatchTable1OfThePaper) {
  EXPECT_DOUBLE_EQ(RigMass(kHips), 10);
  EXPECT_DOUBLE_EQ(RigMass(kSpine), 20);
  EXPECT_DOUBLE_EQ(RigMass(kHead), 5);
  for (int arm : {kLeftArm, kRightArm}) {
    EXPECT_DOUBLE_EQ(RigMass(arm), 2);
    EXPECT_DOUBLE_EQ(RigMass(arm + 1), 1.5);
    EXPECT_DOUBLE_EQ(RigMass(arm + 2), 0.5);
  }
  for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
    EXPECT_DOUBLE_EQ(RigMass(upleg), 5);
    EXPECT_DOUBLE_EQ(RigMass(upleg + 1), 4);
    EXPECT_DOUBLE_EQ(RigMass(upleg + 2), 0.5);
  }
}

TEST(RigMasses, TotalIs62AndEqualsTheSumOfParts) {
  double sum = 0;
  for (int j = 0; j < kRigJointCount; ++j) sum += RigMass(j);
  EXPECT_DOUBLE_EQ(sum, 62);
  EXPECT_DOUBLE_EQ(RigTotalMass(), 62);
}

TEST(RigTails, ChainJointsEndAtTheirChildAndEndJointsAtAnEndPoint) {
  EXPECT_EQ(RigTailChild(kHips), kSpine);
  EXPECT_EQ(RigTailChild(kSpine), kHead);
  EXPECT_EQ(RigTailChild(kLeftArm), kLeftForeArm);
  EXPECT_EQ(RigTailChild(kLeftForeArm), kLeftHand);
  EXPECT_EQ(RigTailChild(kRightArm), kRightForeArm);
  EXPECT_EQ(RigTailChild(kRightForeArm), kRightHand);
  EXPECT_EQ(RigTailChild(kLeftUpLeg), kLeftLeg);
  EXPECT_EQ(RigTailChild(kLeftLeg), kLeftFoot);
  EXPECT_EQ(RigTailChild(kRightUpLeg), kRightLeg);
  EXPECT_EQ(RigTailChild(kRightLeg), kRightFoot);
  for (int j : {kHead, kLeftHand, kRightHand, kLeftFoot, kRightFoot}) {
    EXPECT_EQ(RigTailChild(j), -1) << RigJointName(j);
  }
  for (int j = 0; j < kRigJointCount; ++j) {
    if (RigTailChild(j) >= 0) EXPECT_EQ(RigParent(RigTailChild(j)), j) << RigJointName(j);
  }
}

TEST(RigTails, TailOffsetIsTheChildOffsetOrTheEndOffset) {
  const RigSkeleton s = DefaultRigSkeleton();
  EXPECT_TRUE(s.TailOffset(kLeftArm).isApprox(s.offsets[kLeftForeArm]));
  EXPECT_TRUE(s.TailOffset(kHips).isApprox(s.offsets[kSpine]));
  EXPECT_TRUE(s.TailOffset(kHead).isApprox(s.end_offsets[kHead]));
  EXPECT_DOUBLE_EQ(s.BoneLength(kLeftFoot), s.end_offsets[kLeftFoot].norm());
  for (int j = 0; j < kRigJointCount; ++j) EXPECT_GT(s.BoneLength(j), 0.0) << RigJointName(j);
}

TEST(RigSkeletonValidity, NonFiniteOffsetsAreReported) {
  RigSkeleton s = DefaultRigSkeleton();
  EXPECT_TRUE(s.IsFinite());
  s.end_offsets[kRightFoot].y() = NAN;
  EXPECT_FALSE(s.IsFinite());
  s = DefaultRigSkeleton();
  s.offsets[kLeftLeg].z() = INFINITY;
  EXPECT_FALSE(s.IsFinite());
}

TEST(RigMirror, IsAnInvolutionSwappingLeftAndRight) {
  for (int j = 0; j < kRigJointCount; ++j) {
    EXPECT_EQ(RigMirror(RigMirror(j)), j) << RigJointName(j);
    const std::string name = RigJointName(j);
    const std::string mirror = RigJointName(RigMirror(j));
    if (name.rfind("Left", 0) == 0) {
      EXPECT_EQ(mirror, "Right" + name.substr(4));
    } else if (name.rfind("Right", 0) == 0) {
      EXPECT_EQ(mirror, "Left" + name.substr(5));
    } else {
      EXPECT_EQ(RigMirror(j), j) << name;
    }
    // Mirroring keeps the hierarchy and the masses.
    if (RigParent(j) >= 0) EXPECT_EQ(RigParent(RigMirror(j)), RigMirror(RigParent(j))) << name;
    EXPECT_DOUBLE_EQ(RigMass(RigMirror(j)), RigMass(j)) << name;
  }
}

TEST(DefaultRigSkeleton, StandsWithItsLeftSideTowardsPlusXAndFeetNearTheFloor) {
  const RigSkeleton s = DefaultRigSkeleton();
  EXPECT_GT(s.offsets[kLeftArm].x(), 0);
  EXPECT_LT(s.offsets[kRightArm].x(), 0);
  EXPECT_GT(s.offsets[kLeftUpLeg].x(), 0);
  // Hips 0.95 m up; the ankle is hips + upleg + leg + foot offsets.
  const double ankle_z = s.offsets[kHips].z() + s.offsets[kLeftUpLeg].z() +
                         s.offsets[kLeftLeg].z() + s.offsets[kLeftFoot].z();
  EXPECT_NEAR(s.offsets[kHips].z(), 0.95, 1e-12);
  EXPECT_GT(ankle_z, 0.0);
  EXPECT_LT(ankle_z + s.end_offsets[kLeftFoot].z(), 0.05);
}

}  // namespace
}  // namespace poise
