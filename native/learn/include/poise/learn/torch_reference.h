// LibTorch's evaluation of a model's network: the reference the torch-free
// runtime (network_runtime.h) is tested and benchmarked against. Pass it as
// GeneratorOptions::network to generate through LibTorch.
#pragma once

#include <memory>

#include "poise/motion/motion_generator.h"
#include "poise/net/model.h"

namespace poise {

class TorchReference : public PoseNetworkBackend {
 public:
  explicit TorchReference(const Model& model);
  ~TorchReference() override;

  // history [H][P] raw features, control [C] raw -> out [O] raw, batch 1.
  void Run(const float* history, const float* control, float* out);
  // PoseNetworkBackend: encodes the whole window in `frame`, then Run.
  void Predict(const HistoryWindow& window, const BodyFrame& frame, const float* control,
               float* out) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace poise
