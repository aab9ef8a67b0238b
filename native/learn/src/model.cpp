#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "model_impl.h"

namespace poise {
namespace {

constexpr char kMagic[8] = {'P', 'O', 'I', 'S', 'E', 'M', 'D', 'L'};

uint64_t Fnv1a(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

nlohmann::json VectorJson(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}
Eigen::Vector3d JsonVector(const nlohmann::json& j) {
  return Eigen::Vector3d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

nlohmann::json SkeletonJson(const RigSkeleton& s) {
  nlohmann::json offsets = nlohmann::json::array(), ends = nlohmann::json::array();
  for (int j = 0; j < kRigJointCount; ++j) {
    offsets.push_back(VectorJson(s.offsets[j]));
    ends.push_back(VectorJson(s.end_offsets[j]));
  }
  return {{"joints", kRigJointCount},
          {"offsets", offsets},
          {"end_offsets", ends},
          {"units", "m"},
          {"up", "Z"}};
}

nlohmann::json PoseJson(const RigPose& p) {
  nlohmann::json rotations = nlohmann::json::array();
  for (const auto& q : p.local_rotations) {
    rotations.push_back(nlohmann::json::array({q.w(), q.x(), q.y(), q.z()}));
  }
  return {{"root", VectorJson(p.root_position)}, {"rotations", rotations}};
}

// Appends raw bytes of a trivially copyable value.
template <typename T>
void Put(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Reader {
 public:
  Reader(const std::string& data, const std::string& path) : data_(data), path_(path) {}
  template <typename T>
  T Get(const char* what) {
    T value;
    Need(sizeof(T), what);
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string Bytes(size_t n, const char* what) {
    Need(n, what);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  size_t pos() const { return pos_; }

 private:
  void Need(size_t n, const char* what) {
    if (n > data_.size() - pos_) {
      throw ModelError(path_ + ": the model file is truncated (ends inside " + what +
                       "); re-copy or re-train it");
    }
  }
  const std::string& data_;
  const std::string& path_;
  size_t pos_ = 0;
};

std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(ModelImpl& impl) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& item : impl.network->named_parameters())
    out.emplace_back(item.key(), item.value());
  out.emplace_back("norm.pose_mean", impl.norm.pose_mean);
  out.emplace_back("norm.pose_std", impl.norm.pose_std);
  out.emplace_back("norm.com_mean", impl.norm.com_mean);
  out.emplace_back("norm.com_std", impl.norm.com_std);
  out.emplace_back("norm.out_mean", impl.norm.out_mean);
  out.emplace_back("norm.out_std", impl.norm.out_std);
  return out;
}

nlohmann::json ArchitectureJson(const PoseNetworkOptions& o) {
  return {{"pose_size", o.pose_size},     {"history", o.history}, {"com_size", o.com_size},
          {"output_size", o.output_size}, {"hidden", o.hidden},   {"kernel", o.kernel},
          {"channels", o.channels},       {"fc_relu", o.fc_relu}, {"dropout", o.dropout}};
}

PoseNetworkOptions ArchitectureFromJson(const nlohmann::json& j) {
  PoseNetworkOptions o;
  o.pose_size = j.at("pose_size");
  o.history = j.at("history");
  o.com_size = j.at("com_size");
  o.output_size = j.at("output_size");
  o.hidden = j.at("hidden");
  o.kernel = j.at("kernel");
  o.channels = j.at("channels").get<std::array<int, 3>>();
  o.fc_relu = j.at("fc_relu");
  o.dropout = j.at("dropout");
  return o;
}

}  // namespace

ModelImpl::ModelImpl(const FeatureLayout& layout_in, const PoseNetworkOptions& options)
    : layout(layout_in), network_options(options), network(options) {
  norm.pose_mean = torch::zeros({options.pose_size});
  norm.pose_std = torch::ones({options.pose_size});
  norm.com_mean = torch::zeros({options.com_size});
  norm.com_std = torch::ones({options.com_size});
  norm.out_mean = torch::zeros({options.output_size});
  norm.out_std = torch::ones({options.output_size});
}

torch::Tensor ModelImpl::Predict(const torch::Tensor& history, const torch::Tensor& com) {
  torch::NoGradGuard no_grad;
  network->eval();
  const torch::Tensor h = (history - norm.pose_mean) / norm.pose_std;
  const torch::Tensor c = (com - norm.com_mean) / norm.com_std;
  return network->forward(h, c) * norm.out_std + norm.out_mean;
}

std::shared_ptr<Model> ModelImpl::MakeModel(std::unique_ptr<ModelImpl> impl) {
  return std::shared_ptr<Model>(new Model(std::move(impl)));
}

Model::Model(std::unique_ptr<ModelImpl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

const std::string& Model::preset() const {
  static const std::string paper = "paper", poise = "poise";
  return impl_->layout.preset == Preset::kPaper ? paper : poise;
}
int Model::history() const { return impl_->layout.history; }
const RigSkeleton& Model::skeleton() const { return impl_->skeleton; }
const RigPose& Model::standing_pose() const { return impl_->standing_pose; }

std::vector<std::string> Model::validation_clips() const {
  return impl_->training.value("validation_clips", std::vector<std::string>{});
}

std::string Model::Describe() const {
  std::ostringstream out;
  out << "Poise model, preset " << preset() << ", history " << history() << " frames, "
      << impl_->network_options.output_size << " outputs, COM input at t";
  for (size_t i = 1; i < impl_->layout.com_offsets.size(); ++i) {
    out << (i == 1 ? " and t+" : ",") << impl_->layout.com_offsets[i];
  }
  if (impl_->layout.com_sigma_xy > 0) {
    out << " (low-passed, " << impl_->layout.com_sigma_xy << "/" << impl_->layout.com_sigma_z
        << " frames)";
  }
  if (impl_->layout.facing) out << ", facing";
  if (impl_->layout.phase) out << ", gait phase";
  if (impl_->training.contains("summary"))
    out << "; " << impl_->training["summary"].get<std::string>();
  return out.str();
}

void Model::Save(const std::string& path) const {
  ModelImpl& impl = *impl_;
  nlohmann::json header = {
      {"preset", preset()},
      {"history", impl.layout.history},
      {"com_offsets", impl.layout.com_offsets},
      {"control",
       {{"com_sigma_xy", impl.layout.com_sigma_xy},
        {"com_sigma_z", impl.layout.com_sigma_z},
        {"facing", impl.layout.facing},
        {"phase", impl.layout.phase}}},
      {"rig", SkeletonJson(impl.skeleton)},
      {"standing_pose", PoseJson(impl.standing_pose)},
      {"architecture", ArchitectureJson(impl.network_options)},
      {"features",
       {{"frame", "previous root on the floor, its heading"},
        {"rotations", impl.layout.preset == Preset::kPaper ? "axis-angle" : "6D"}}},
      {"training", impl.training},
  };
  std::string out(kMagic, sizeof(kMagic));
  Put(&out, static_cast<uint32_t>(kModelFormatVersion));
  const std::string text = header.dump();
  Put(&out, static_cast<uint64_t>(text.size()));
  out += text;
  const auto tensors = NamedTensors(impl);
  Put(&out, static_cast<uint32_t>(tensors.size()));
  for (const auto& [name, tensor] : tensors) {
    const torch::Tensor t = tensor.detach().to(torch::kFloat32).contiguous();
    Put(&out, static_cast<uint32_t>(name.size()));
    out += name;
    Put(&out, static_cast<uint32_t>(t.dim()));
    for (int64_t d : t.sizes()) Put(&out, d);
    out.append(reinterpret_cast<const char*>(t.data_ptr<float>()), t.numel() * sizeof(float));
  }
  Put(&out, Fnv1a(out.data(), out.size()));
  // Write beside the target and rename, so a crash never leaves half a model.
  const std::string temp = path + ".part";
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    file.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!file) throw ModelError(path + ": cannot write the model file");
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    throw ModelError(path + ": cannot move the written model into place");
  }
}

std::shared_ptr<Model> Model::Load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw ModelError(path +
                     ": no such model file; pass --model PATH or train one with `poise train`");
  }
  const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw ModelError(path + ": not a Poise model (no POISEMDL signature)");
  }
  Reader in(data, path);
  in.Bytes(sizeof(kMagic), "the signature");
  const uint32_t version = in.Get<uint32_t>("the format version");
  if (version != kModelFormatVersion) {
    throw ModelError(path + ": model format version " + std::to_string(version) +
                     ", this Poise reads version " + std::to_string(kModelFormatVersion) +
                     "; re-train the model with this version's `poise train`");
  }
  if (data.size() < 8 + 4 + 8) throw ModelError(path + ": the model file is truncated");
  uint64_t stored_hash;
  std::memcpy(&stored_hash, data.data() + data.size() - 8, 8);
  const uint64_t header_size = in.Get<uint64_t>("the header size");
  if (header_size > data.size()) {
    throw ModelError(path + ": the model file is truncated (ends inside the header)");
  }
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(in.Bytes(header_size, "the header"));
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(path + ": the model header is corrupt (" + e.what() + ")");
  }
  std::unique_ptr<ModelImpl> impl;
  try {
    FeatureLayout layout =
        FeatureLayout::For(ParsePreset(header.at("preset")), header.at("history"));
    layout.com_offsets = header.at("com_offsets").get<std::vector<int>>();
    // Models written before the control block read the raw COM only.
    const nlohmann::json control = header.value("control", nlohmann::json::object());
    layout.com_sigma_xy = control.value("com_sigma_xy", 0.0);
    layout.com_sigma_z = control.value("com_sigma_z", 0.0);
    layout.facing = control.value("facing", false);
    layout.phase = control.value("phase", false);
    const PoseNetworkOptions architecture = ArchitectureFromJson(header.at("architecture"));
    if (architecture.com_size != layout.com_size() ||
        architecture.output_size != layout.output_size() ||
        architecture.pose_size != layout.pose_size()) {
      throw ModelError(path +
                       ": the network's input and output sizes do not match its feature "
                       "layout; the file is inconsistent, re-train it");
    }
    impl = std::make_unique<ModelImpl>(layout, architecture);
    const auto& rig = header.at("rig");
    if (rig.at("joints") != kRigJointCount)
      throw ModelError(path + ": the model is for another rig");
    for (int j = 0; j < kRigJointCount; ++j) {
      impl->skeleton.offsets[j] = JsonVector(rig.at("offsets").at(j));
      impl->skeleton.end_offsets[j] = JsonVector(rig.at("end_offsets").at(j));
    }
    const auto& standing = header.at("standing_pose");
    impl->standing_pose.root_position = JsonVector(standing.at("root"));
    for (int j = 0; j < kRigJointCount; ++j) {
      const auto& q = standing.at("rotations").at(j);
      impl->standing_pose.local_rotations[j] =
          Eigen::Quaterniond(q.at(0), q.at(1), q.at(2), q.at(3)).normalized();
    }
    impl->training = header.value("training", nlohmann::json::object());
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(path + ": the model header is incomplete or of another version (" + e.what() +
                     ")");
  }
  auto tensors = NamedTensors(*impl);
  const uint32_t count = in.Get<uint32_t>("the tensor count");
  if (count != tensors.size()) {
    throw ModelError(path + ": the model holds " + std::to_string(count) + " tensors, expected " +
                     std::to_string(tensors.size()) + " for its architecture");
  }
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : tensors) {
    const uint32_t name_size = in.Get<uint32_t>("a tensor name");
    const std::string stored = in.Bytes(name_size, "a tensor name");
    if (stored != name)
      throw ModelError(path + ": expected tensor '" + name + "', found '" + stored + "'");
    const uint32_t rank = in.Get<uint32_t>("a tensor shape");
    std::vector<int64_t> dims;
    for (uint32_t d = 0; d < rank && d < 8; ++d) dims.push_back(in.Get<int64_t>("a tensor shape"));
    if (dims != tensor.sizes().vec()) {
      throw ModelError(path + ": tensor '" + name + "' has the wrong shape for the architecture");
    }
    const std::string bytes = in.Bytes(tensor.numel() * sizeof(float), "tensor data");
    tensor.copy_(
        torch::from_blob(const_cast<char*>(bytes.data()), tensor.sizes(), torch::kFloat32));
  }
  if (in.pos() + 8 != data.size()) throw ModelError(path + ": unexpected bytes after the tensors");
  if (Fnv1a(data.data(), data.size() - 8) != stored_hash) {
    throw ModelError(path +
                     ": the model file is corrupt (checksum mismatch); re-copy or re-train it");
  }
  impl->network->eval();
  return ModelImpl::MakeModel(std::move(impl));
}

}  // namespace poise
