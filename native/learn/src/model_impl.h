// The inside of a Model (private to poise_learn): network, feature layout,
// normalisation and rig.
#pragma once

#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include "poise/model.h"
#include "pose_features.h"
#include "pose_network.h"

namespace poise {

// Per-feature mean and standard deviation of the training split.
struct Normalisation {
  torch::Tensor pose_mean, pose_std;  // [pose_size], history frames
  torch::Tensor com_mean, com_std;    // [com_size]
  torch::Tensor out_mean, out_std;    // [output_size]
};

class ModelImpl {
 public:
  ModelImpl(const FeatureLayout& layout, const PoseNetworkOptions& options);

  // Raw (un-normalised) features in, raw outputs out. history [B, H, P],
  // com [B, C] -> [B, O]. Inference mode, no gradients.
  torch::Tensor Predict(const torch::Tensor& history, const torch::Tensor& com);

  // Wraps a trained ModelImpl into a Model.
  static std::shared_ptr<Model> MakeModel(std::unique_ptr<ModelImpl> impl);

  FeatureLayout layout;
  PoseNetworkOptions network_options;
  PoseNetwork network{nullptr};
  Normalisation norm;
  RigSkeleton skeleton;
  RigPose standing_pose;
  nlohmann::json training = nlohmann::json::object();  // provenance, figures
};

}  // namespace poise
