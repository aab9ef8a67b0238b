// The networks, in LibTorch.
//
// Both presets share the paper's convolutional trunk over the pose history
// (Table 2: three Conv1d layers, kernel 10, 32/64/128 filters, max pooling 2,
// ReLU after the first two), whose flattened features are concatenated with
// the COM inputs and mapped by two fully connected layers to the pose:
//   paper: no non-linearity between the FC layers (as published), no dropout;
//   poise: ReLU and dropout between them.
#pragma once

#include <torch/torch.h>

#include "poise/net/model.h"

namespace poise {

// The sizes (model.h NetworkShape; dropout is used in training only).
using PoseNetworkOptions = NetworkShape;

class PoseNetworkImpl : public torch::nn::Module {
 public:
  explicit PoseNetworkImpl(const PoseNetworkOptions& options);
  // history: [B, H, pose_size] (normalised), com: [B, com_size] -> [B, output_size]
  torch::Tensor forward(const torch::Tensor& history, const torch::Tensor& com);
  const PoseNetworkOptions& options() const { return options_; }

 private:
  PoseNetworkOptions options_;
  torch::nn::Conv1d conv0_{nullptr}, conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Linear fc0_{nullptr}, fc1_{nullptr};
  torch::nn::Dropout dropout_{nullptr};
};
TORCH_MODULE(PoseNetwork);

}  // namespace poise
