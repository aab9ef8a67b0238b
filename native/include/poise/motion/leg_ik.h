// Two-bone leg IK on the rig: moves a foot's ankle to a target by rotating
// UpLeg and Leg about the knee hinge (the plane of hip, knee and ankle; the
// thigh's own axis when the leg is nearly straight), keeping the foot's world
// rotation. Used by foot locking; the COM moves a little with the legs.
#pragma once

#include "poise/rig/rig.h"

namespace poise {

// `leg` is kLeftUpLeg or kRightUpLeg. Targets out of reach are approached as
// far as the leg allows (never a straight, locked knee: 0.5% slack).
void SolveLegIk(const RigSkeleton& skeleton, int upleg, const Eigen::Vector3d& ankle_target,
                RigPose* pose);

}  // namespace poise
