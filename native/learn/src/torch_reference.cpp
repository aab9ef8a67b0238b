#include "poise/learn/torch_reference.h"

#include <cstring>

#include "torch_model.h"

namespace poise {

struct TorchReference::State {
  std::unique_ptr<TorchModel> model;
  std::vector<float> history;
};

TorchReference::TorchReference(const Model& model) : state_(std::make_unique<State>()) {
  state_->model = TorchModel::FromModel(model);
  state_->history.resize(static_cast<size_t>(model.history()) * model.layout().pose_size());
}

TorchReference::~TorchReference() = default;

void TorchReference::Run(const float* history, const float* control, float* out) {
  const FeatureLayout& layout = state_->model->layout;
  const torch::Tensor h = torch::from_blob(
      const_cast<float*>(history), {1, layout.history, layout.pose_size()}, torch::kFloat32);
  const torch::Tensor c =
      torch::from_blob(const_cast<float*>(control), {1, layout.com_size()}, torch::kFloat32);
  const torch::Tensor o = state_->model->Predict(h, c).contiguous();
  std::memcpy(out, o.data_ptr<float>(), sizeof(float) * o.numel());
}

void TorchReference::Predict(const HistoryWindow& window, const BodyFrame& frame,
                             const float* control, float* out) {
  window.Encode(frame, state_->history.data());
  Run(state_->history.data(), control, out);
}

}  // namespace poise
