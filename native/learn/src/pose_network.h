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

namespace poise {

struct PoseNetworkOptions {
  int pose_size = 48;  // features per history frame (input channels)
  int history = 90;    // frames of history
  int com_size = 3;    // COM inputs
  int output_size = 48;
  int hidden = 256;  // width of the first FC layer (not given in the paper)
  int kernel = 10;
  std::array<int, 3> channels{32, 64, 128};
  bool fc_relu = false;
  double dropout = 0.0;

  // Length of the trunk's output sequence for this history (3 for H = 90).
  int TrunkLength() const;
};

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
