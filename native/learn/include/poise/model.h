// A trained Poise model: network weights plus everything needed to use them
// (history length, feature layout, normalisation, the rig it animates).
//
// File format (little endian), versioned so old files are refused clearly:
//   8 bytes  magic "POISEMDL"
//   u32      format version (kModelFormatVersion)
//   u64      header length, then the header: JSON text with "preset",
//            "history", "rig" (offsets, end offsets), "standing_pose",
//            "architecture", "features", "normalisation", "training".
//   u32      tensor count, then per tensor: u32 name length, name,
//            u32 rank, i64 dims[rank], float32 data.
//   u64      FNV-1a hash of everything before it (detects truncation and
//            corruption).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "poise/rig.h"

namespace poise {

inline constexpr unsigned kModelFormatVersion = 1;

// What a model file cannot be: what() says which file and what is wrong.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ModelImpl;  // LibTorch modules; private to the learning library

// Network presets.
//  "paper": the paper's network exactly (48 values per frame: 15 axis-angle
//           rotations + root position; 3 COM values in).
//  "poise": 6D rotations, root velocity in the body frame, foot contacts,
//           future COM samples, a non-linearity between the FC layers,
//           dropout, trained with noise on the history.
class Model {
 public:
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // Loads a model file. Throws ModelError naming the file when it is missing,
  // not a Poise model, of another format version, truncated or corrupt.
  static std::shared_ptr<Model> Load(const std::string& path);
  void Save(const std::string& path) const;

  const std::string& preset() const;
  int history() const;                   // H, frames of history the network reads
  const RigSkeleton& skeleton() const;   // the rig it animates, metres
  const RigPose& standing_pose() const;  // at the origin, facing -Y
  std::string Describe() const;          // one paragraph for `poise` output
  // Clips held out from training, relative to the training folder.
  std::vector<std::string> validation_clips() const;

  ModelImpl& impl() const { return *impl_; }

 private:
  friend class ModelImpl;
  explicit Model(std::unique_ptr<ModelImpl> impl);
  std::unique_ptr<ModelImpl> impl_;
};

}  // namespace poise
