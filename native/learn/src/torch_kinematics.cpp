#include "torch_kinematics.h"

namespace poise {

torch::Tensor SixDToMatrix(const torch::Tensor& six) {
  using torch::indexing::Slice;
  const torch::Tensor a = six.index({"...", Slice(0, 3)});
  const torch::Tensor b = six.index({"...", Slice(3, 6)});
  const torch::Tensor x = a / a.norm(2, -1, true).clamp_min(1e-8);
  torch::Tensor y = b - (x * b).sum(-1, true) * x;
  y = y / y.norm(2, -1, true).clamp_min(1e-8);
  const torch::Tensor z = torch::cross(x, y, -1);
  return torch::stack({x, y, z}, -1);  // columns
}

TorchRig::TorchRig(const RigSkeleton& skeleton) {
  offsets_ = torch::empty({kRigJointCount, 3});
  tails_ = torch::empty({kRigJointCount, 3});
  weights_ = torch::empty({2 * kRigJointCount});
  for (int j = 0; j < kRigJointCount; ++j) {
    const Eigen::Vector3d tail = skeleton.TailOffset(j);
    for (int k = 0; k < 3; ++k) {
      offsets_[j][k] = skeleton.offsets[j][k];
      tails_[j][k] = tail[k];
    }
    const double w = RigMass(j) / (2 * RigTotalMass());
    weights_[j] = w;
    weights_[kRigJointCount + j] = w;
  }
}

torch::Tensor TorchRig::Points(const torch::Tensor& features) const {
  using torch::indexing::Slice;
  const int64_t b = features.size(0);
  const torch::Tensor root = features.index({Slice(), Slice(0, 3)});
  const torch::Tensor local =
      SixDToMatrix(features.index({Slice(), Slice(3, 3 + 6 * kRigJointCount)})
                       .reshape({b, kRigJointCount, 6}));  // [B, 15, 3, 3]
  std::vector<torch::Tensor> rotation(kRigJointCount), position(kRigJointCount);
  rotation[kHips] = local.select(1, kHips);
  position[kHips] = root;
  for (int j = 1; j < kRigJointCount; ++j) {
    const int parent = RigParent(j);
    rotation[j] = torch::matmul(rotation[parent], local.select(1, j));
    position[j] = position[parent] + torch::matmul(rotation[parent], offsets_[j]);
  }
  std::vector<torch::Tensor> points = position;
  for (int j = 0; j < kRigJointCount; ++j) {
    points.push_back(position[j] + torch::matmul(rotation[j], tails_[j]));
  }
  return torch::stack(points, 1);
}

torch::Tensor TorchRig::CenterOfMass(const torch::Tensor& points) const {
  return (points * weights_.view({1, -1, 1})).sum(1);
}

}  // namespace poise
