#include "poise/net/network_runtime.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "net/network_kernels.h"

namespace poise {
namespace {

// Output length of a convolution of kernel k, then of a max pooling of 2.
int Convolved(int length, int kernel) { return length - kernel + 1; }

// ReLU (when `relu`) and max pooling of 2 over frame-major rows of `channels`.
void Pool(const float* in, int rows, int channels, bool relu, float* out) {
  for (int r = 0; r < rows / 2; ++r) {
    const float* a = in + static_cast<size_t>(2 * r) * channels;
    const float* b = a + channels;
    float* o = out + static_cast<size_t>(r) * channels;
    for (int c = 0; c < channels; ++c) {
      const float m = std::max(a[c], b[c]);
      o[c] = relu ? std::max(m, 0.f) : m;
    }
  }
}

}  // namespace

NetworkWorkspace::NetworkWorkspace(const PoseNetworkRuntime& runtime) : runtime_(&runtime) {
  const NetworkShape& s = runtime.shape();
  const int h = s.history, k = s.kernel;
  const int n0 = Convolved(h, k), p0 = n0 / 2, n1 = Convolved(p0, k), p1 = n1 / 2;
  const int n2 = Convolved(p1, k);
  const int dependent = static_cast<int>(FrameDependentChannels(runtime.layout()).size());
  const int local = s.pose_size - dependent;
  local_.resize(static_cast<size_t>(2 * h) * local);
  local_columns_.resize(static_cast<size_t>(2 * h) * s.channels[0]);
  full_local_.resize(static_cast<size_t>(h) * local);
  dependent_.resize(static_cast<size_t>(h) * dependent);
  conv0_.resize(static_cast<size_t>(2 * n0) * s.channels[0]);  // and Run(history)'s local part
  pool0_.resize(static_cast<size_t>(p0) * s.channels[0]);
  conv1_.resize(static_cast<size_t>(n1) * s.channels[1]);
  pool1_.resize(static_cast<size_t>(p1) * s.channels[1]);
  conv2_.resize(static_cast<size_t>(n2) * s.channels[2]);
  features_.resize(s.FeatureCount());
  hidden_.resize(s.hidden);
}

PoseNetworkRuntime::PoseNetworkRuntime(const Model& model)
    : layout_(model.layout()), shape_(model.network()) {
  const NetworkShape& s = shape_;
  const int p = s.pose_size, k = s.kernel, c0 = s.channels[0], c1 = s.channels[1];
  const int c2 = s.channels[2], length = s.TrunkLength(), features = s.FeatureCount();
  dependent_channels_ = FrameDependentChannels(layout_);
  for (int c = 0; c < p; ++c) {
    if (!std::binary_search(dependent_channels_.begin(), dependent_channels_.end(), c))
      local_channels_.push_back(c);
  }
  const int local = static_cast<int>(local_channels_.size());
  const int dependent = static_cast<int>(dependent_channels_.size());
  auto values = [&](const char* name) -> const std::vector<float>& {
    return model.tensor(name).values;
  };

  // Conv1d weights [out][in][k] -> [k * in + i][out], split by input channel kind.
  const std::vector<float>& w0 = values("conv0.weight");
  conv0_local_.resize(static_cast<size_t>(k) * local * c0);
  conv0_dependent_.resize(static_cast<size_t>(k) * dependent * c0);
  for (int o = 0; o < c0; ++o) {
    for (int t = 0; t < k; ++t) {
      for (int i = 0; i < local; ++i) {
        conv0_local_[(static_cast<size_t>(t) * local + i) * c0 + o] =
            w0[(static_cast<size_t>(o) * p + local_channels_[i]) * k + t];
      }
      for (int i = 0; i < dependent; ++i) {
        conv0_dependent_[(static_cast<size_t>(t) * dependent + i) * c0 + o] =
            w0[(static_cast<size_t>(o) * p + dependent_channels_[i]) * k + t];
      }
    }
  }
  auto conv = [&](const char* name, int in, int out, std::vector<float>* to) {
    const std::vector<float>& w = values(name);
    to->resize(static_cast<size_t>(k) * in * out);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i)
        for (int t = 0; t < k; ++t)
          (*to)[(static_cast<size_t>(t) * in + i) * out + o] =
              w[(static_cast<size_t>(o) * in + i) * k + t];
  };
  conv("conv1.weight", c0, c1, &conv1_);
  conv("conv2.weight", c1, c2, &conv2_);
  // fc0 reads LibTorch's flattened [channel][position] trunk; ours is
  // [position][channel], then the control inputs.
  const std::vector<float>& f0 = values("fc0.weight");
  fc0_.resize(static_cast<size_t>(features) * s.hidden);
  for (int h = 0; h < s.hidden; ++h) {
    for (int l = 0; l < length; ++l)
      for (int c = 0; c < c2; ++c)
        fc0_[(static_cast<size_t>(l) * c2 + c) * s.hidden + h] =
            f0[static_cast<size_t>(h) * features + c * length + l];
    for (int j = c2 * length; j < features; ++j)
      fc0_[static_cast<size_t>(j) * s.hidden + h] = f0[static_cast<size_t>(h) * features + j];
  }
  const std::vector<float>& f1 = values("fc1.weight");
  fc1_.resize(static_cast<size_t>(s.hidden) * s.output_size);
  for (int o = 0; o < s.output_size; ++o)
    for (int h = 0; h < s.hidden; ++h)
      fc1_[static_cast<size_t>(h) * s.output_size + o] = f1[static_cast<size_t>(o) * s.hidden + h];
  conv0_bias_ = values("conv0.bias");
  conv1_bias_ = values("conv1.bias");
  conv2_bias_ = values("conv2.bias");
  fc0_bias_ = values("fc0.bias");
  fc1_bias_ = values("fc1.bias");
  auto inverse = [](std::vector<float> v) {
    for (float& x : v) x = 1.f / x;
    return v;
  };
  pose_mean_ = values("norm.pose_mean");
  pose_inv_std_ = inverse(values("norm.pose_std"));
  com_mean_ = values("norm.com_mean");
  com_inv_std_ = inverse(values("norm.com_std"));
  out_mean_ = values("norm.out_mean");
  out_std_ = values("norm.out_std");
}

void PoseNetworkRuntime::Validate(const NetworkWorkspace& workspace) const {
  if (workspace.runtime_ != this) {
    throw std::invalid_argument(
        "the network workspace was made for another model's runtime; make one with "
        "NetworkWorkspace(model.runtime())");
  }
}

void PoseNetworkRuntime::NormaliseLocal(const float* pose_features, float* out) const {
  for (size_t i = 0; i < local_channels_.size(); ++i) {
    const int c = local_channels_[i];
    out[i] = (pose_features[c] - pose_mean_[c]) * pose_inv_std_[c];
  }
}

void PoseNetworkRuntime::LocalColumn(const float* rows, float* column) const {
  const int local = static_cast<int>(local_channels_.size());
  SlidingProduct(conv0_local_.data(), nullptr, shape_.channels[0], shape_.kernel * local, rows,
                 local, 1, column);
}

void PoseNetworkRuntime::RunTrunk(const float* control, float* out, NetworkWorkspace* ws) const {
  const NetworkShape& s = shape_;
  const int k = s.kernel, c0 = s.channels[0], c1 = s.channels[1], c2 = s.channels[2];
  const int n0 = Convolved(s.history, k), p0 = n0 / 2, n1 = Convolved(p0, k), p1 = n1 / 2;
  const int n2 = Convolved(p1, k), length = s.TrunkLength();
  Pool(ws->conv0_.data(), n0, c0, true, ws->pool0_.data());
  SlidingProduct(conv1_.data(), conv1_bias_.data(), c1, k * c0, ws->pool0_.data(), c0, n1,
                 ws->conv1_.data());
  Pool(ws->conv1_.data(), n1, c1, true, ws->pool1_.data());
  SlidingProduct(conv2_.data(), conv2_bias_.data(), c2, k * c1, ws->pool1_.data(), c1, n2,
                 ws->conv2_.data());
  float* features = ws->features_.data();
  Pool(ws->conv2_.data(), n2, c2, false, features);
  for (int j = 0; j < s.com_size; ++j) {
    features[length * c2 + j] = (control[j] - com_mean_[j]) * com_inv_std_[j];
  }
  SlidingProduct(fc0_.data(), fc0_bias_.data(), s.hidden, s.FeatureCount(), features, 0, 1,
                 ws->hidden_.data());
  if (s.fc_relu) {
    for (float& v : ws->hidden_) v = std::max(v, 0.f);
  }
  SlidingProduct(fc1_.data(), fc1_bias_.data(), s.output_size, s.hidden, ws->hidden_.data(), 0, 1,
                 out);
  for (int o = 0; o < s.output_size; ++o) out[o] = out[o] * out_std_[o] + out_mean_[o];
}

void PoseNetworkRuntime::Run(const float* history, const float* control, float* out,
                             NetworkWorkspace* ws) const {
  Validate(*ws);
  const NetworkShape& s = shape_;
  const int p = s.pose_size, k = s.kernel, c0 = s.channels[0];
  const int n0 = Convolved(s.history, k);
  const int local = static_cast<int>(local_channels_.size());
  const int dependent = static_cast<int>(dependent_channels_.size());
  for (int f = 0; f < s.history; ++f) {
    const float* row = history + static_cast<size_t>(f) * p;
    NormaliseLocal(row, ws->full_local_.data() + static_cast<size_t>(f) * local);
    float* d = ws->dependent_.data() + static_cast<size_t>(f) * dependent;
    for (int i = 0; i < dependent; ++i) {
      const int c = dependent_channels_[i];
      d[i] = (row[c] - pose_mean_[c]) * pose_inv_std_[c];
    }
  }
  float* conv0 = ws->conv0_.data();
  float* local_part = conv0 + static_cast<size_t>(n0) * c0;
  SlidingProduct(conv0_dependent_.data(), conv0_bias_.data(), c0, k * dependent,
                 ws->dependent_.data(), dependent, n0, conv0);
  SlidingProduct(conv0_local_.data(), nullptr, c0, k * local, ws->full_local_.data(), local, n0,
                 local_part);
  for (int i = 0; i < n0 * c0; ++i) conv0[i] += local_part[i];
  RunTrunk(control, out, ws);
}

void PoseNetworkRuntime::Run(const HistoryWindow& window, const BodyFrame& frame,
                             const float* control, float* out, NetworkWorkspace* ws) const {
  Validate(*ws);
  const NetworkShape& s = shape_;
  const int h = s.history, k = s.kernel, c0 = s.channels[0];
  const int n0 = Convolved(h, k);
  if (window.capacity() != h || window.layout().pose_size() != s.pose_size) {
    throw std::invalid_argument(
        "the history window is not this network's (H = " + std::to_string(h) + ")");
  }
  if (!window.full()) {
    throw std::invalid_argument("the history window holds " + std::to_string(window.size()) +
                                " poses; the network reads " + std::to_string(h));
  }
  const int local = static_cast<int>(local_channels_.size());
  const int dependent = static_cast<int>(dependent_channels_.size());
  // Bring the cache up to the window: its new poses, or all of them.
  uint64_t fresh = window.pushed() - ws->cached_pushed_;
  if (ws->cached_epoch_ != window.epoch() || fresh > static_cast<uint64_t>(h)) {
    ws->rows_ = 0;
    fresh = h;
  }
  for (int f = h - static_cast<int>(fresh); f < h; ++f) {
    if (ws->rows_ == 2 * h) {  // compact: keep the last H - 1 rows and their columns
      const int keep = h - 1, from = ws->rows_ - keep;
      std::memmove(ws->local_.data(), ws->local_.data() + static_cast<size_t>(from) * local,
                   sizeof(float) * keep * local);
      std::memmove(ws->local_columns_.data(),
                   ws->local_columns_.data() + static_cast<size_t>(from) * c0,
                   sizeof(float) * std::max(0, keep - k + 1) * c0);
      ws->rows_ = keep;
    }
    NormaliseLocal(window.world_features(f),
                   ws->local_.data() + static_cast<size_t>(ws->rows_) * local);
    ++ws->rows_;
    if (ws->rows_ >= k) {
      const int first = ws->rows_ - k;
      LocalColumn(ws->local_.data() + static_cast<size_t>(first) * local,
                  ws->local_columns_.data() + static_cast<size_t>(first) * c0);
    }
  }
  ws->cached_epoch_ = window.epoch();
  ws->cached_pushed_ = window.pushed();

  window.EncodeFrameDependent(frame, ws->dependent_.data());
  for (int f = 0; f < h; ++f) {
    float* d = ws->dependent_.data() + static_cast<size_t>(f) * dependent;
    for (int i = 0; i < dependent; ++i) {
      const int c = dependent_channels_[i];
      d[i] = (d[i] - pose_mean_[c]) * pose_inv_std_[c];
    }
  }
  float* conv0 = ws->conv0_.data();
  SlidingProduct(conv0_dependent_.data(), conv0_bias_.data(), c0, k * dependent,
                 ws->dependent_.data(), dependent, n0, conv0);
  const float* columns = ws->local_columns_.data() + static_cast<size_t>(ws->rows_ - h) * c0;
  for (int i = 0; i < n0 * c0; ++i) conv0[i] += columns[i];
  RunTrunk(control, out, ws);
}

const char* PoseNetworkRuntime::Instructions() { return SlidingProductInstructions(); }

int64_t PoseNetworkRuntime::MultiplyAddsFull() const {
  const NetworkShape& s = shape_;
  const int64_t k = s.kernel, c0 = s.channels[0], c1 = s.channels[1], c2 = s.channels[2];
  const int64_t n0 = Convolved(s.history, s.kernel), n1 = Convolved(n0 / 2, s.kernel);
  const int64_t n2 = Convolved(n1 / 2, s.kernel);
  return n0 * c0 * s.pose_size * k + n1 * c1 * c0 * k + n2 * c2 * c1 * k +
         int64_t{s.hidden} * s.FeatureCount() + int64_t{s.output_size} * s.hidden;
}

int64_t PoseNetworkRuntime::MultiplyAddsIncremental() const {
  const NetworkShape& s = shape_;
  const int64_t k = s.kernel, c0 = s.channels[0];
  const int64_t n0 = Convolved(s.history, s.kernel);
  const int64_t dependent = static_cast<int64_t>(dependent_channels_.size());
  const int64_t local = static_cast<int64_t>(local_channels_.size());
  return MultiplyAddsFull() - n0 * c0 * s.pose_size * k + n0 * c0 * dependent * k + c0 * local * k;
}

}  // namespace poise
