#include "pose_network.h"

#include <stdexcept>

namespace poise {

PoseNetworkImpl::PoseNetworkImpl(const PoseNetworkOptions& options) : options_(options) {
  if (options.TrunkLength() < 1) {
    throw std::invalid_argument("history of " + std::to_string(options.history) +
                                " frames is too short for three convolutions of kernel " +
                                std::to_string(options.kernel));
  }
  using torch::nn::Conv1dOptions;
  conv0_ = register_module("conv0", torch::nn::Conv1d(Conv1dOptions(
                                        options.pose_size, options.channels[0], options.kernel)));
  conv1_ = register_module("conv1", torch::nn::Conv1d(Conv1dOptions(
                                        options.channels[0], options.channels[1], options.kernel)));
  conv2_ = register_module("conv2", torch::nn::Conv1d(Conv1dOptions(
                                        options.channels[1], options.channels[2], options.kernel)));
  const int features = options.channels[2] * options.TrunkLength() + options.com_size;
  fc0_ = register_module("fc0", torch::nn::Linear(features, options.hidden));
  fc1_ = register_module("fc1", torch::nn::Linear(options.hidden, options.output_size));
  dropout_ = register_module("dropout", torch::nn::Dropout(options.dropout));
}

torch::Tensor PoseNetworkImpl::forward(const torch::Tensor& history, const torch::Tensor& com) {
  namespace F = torch::nn::functional;
  torch::Tensor x = history.transpose(1, 2);  // [B, C, H] for Conv1d
  x = F::max_pool1d(torch::relu(conv0_(x)), F::MaxPool1dFuncOptions(2));
  x = F::max_pool1d(torch::relu(conv1_(x)), F::MaxPool1dFuncOptions(2));
  x = F::max_pool1d(conv2_(x), F::MaxPool1dFuncOptions(2));
  x = torch::cat({x.flatten(1), com}, 1);
  x = fc0_(x);
  if (options_.fc_relu) x = torch::relu(x);
  if (options_.dropout > 0) x = dropout_(x);
  return fc1_(x);
}

}  // namespace poise
