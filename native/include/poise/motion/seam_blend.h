// Continuing motion from a seed without a jump at the seam.
//
// A bake that continues the current action gives the generator the last
// frames before the seam as its history. The network's first pose then
// differs from where that history was going (by up to 15 cm at the hands
// on held-out walks), though it moves on smoothly from there. Like
// inertialization (Bollo, GDC 2016), the difference is carried and decays:
// each joint's local rotation on the first generated frame is offset to the
// seed's last rotation advanced by its last frame's rotation velocity, and
// that offset fades out over `frames` frames (a smoothstep, so it leaves the
// generated motion with no kink). The root's position is not touched: the
// COM constraint sets it (apply it again to the blended frames).
#pragma once

#include <vector>

#include "poise/rig/rig.h"

namespace poise {

inline constexpr int kSeamBlendFrames = 10;  // 0.33 s at 30 fps

// Blends `poses` (generated, the frames after `seed`) out of `seed`. Does
// nothing with fewer than two seed poses (a start from standing) or no
// generated pose.
void BlendFromSeed(const std::vector<RigPose>& seed, std::vector<RigPose>* poses,
                   int frames = kSeamBlendFrames);

}  // namespace poise
