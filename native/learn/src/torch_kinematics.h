// Differentiable forward kinematics and centre of mass of the rig in
// LibTorch, for losses on what a predicted pose *does* rather than on its
// numbers alone.
//
// Input: raw (un-normalised) pose features of the poise preset, [B, >= 93]:
// root in the body frame (3), Hips 6D relative to the body frame (6), 14
// local 6D rotations (pose_features.h). Output: the 15 joint positions and
// the 15 tails (the rig's end points for Head, hands and feet), in the body
// frame, metres; and the COM by the rig's definition (center_of_mass.h: each
// part's mass at the midpoint of joint and tail). Matches the Eigen
// ForwardKinematics and CenterOfMass to float precision (tested).
#pragma once

#include <torch/torch.h>

#include "poise/rig/rig.h"

namespace poise {

// 6D rotation features [..., 6] (first two matrix columns) -> [..., 3, 3],
// by Gram-Schmidt, as FromSixD (pose_features.h).
torch::Tensor SixDToMatrix(const torch::Tensor& six);

class TorchRig {
 public:
  explicit TorchRig(const RigSkeleton& skeleton);
  // [B, >= 93] -> [B, 30, 3]: joints 0..14, then tails 0..14.
  torch::Tensor Points(const torch::Tensor& features) const;
  // [B, 30, 3] -> [B, 3].
  torch::Tensor CenterOfMass(const torch::Tensor& points) const;

 private:
  torch::Tensor offsets_;  // [15, 3]
  torch::Tensor tails_;    // [15, 3]
  torch::Tensor weights_;  // [30]: mass / (2 * total) for each joint and tail
};

}  // namespace poise
