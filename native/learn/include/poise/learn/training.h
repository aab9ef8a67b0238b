// Training a model with LibTorch on the CPU.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "poise/net/model.h"

namespace poise {

struct TrainingOptions {
  std::vector<std::string> folders;  // BVH folders (any supported skeleton)
  std::string output;                // model file; OUTPUT.ckpt holds the resumable state
  std::string preset = "poise";
  int epochs = 0;  // 0: the preset's default
  int threads = 2;
  unsigned seed = 1;
  int history = 90;
  int batch_size = 256;
  // Frames after t whose COM path samples are inputs (poise preset only; the
  // first must be 0, increasing, at most 90). Empty: the preset's default.
  std::vector<int> com_offsets;
  // Upper bound on samples drawn per epoch (0: all); keeps an epoch short.
  long samples_per_epoch = 0;
  // Ablation switches (all on by default): the kinematic losses on positions
  // and COM and rollout training (poise preset), and the synthetic crouch
  // variants in the data set.
  bool kinematic_loss = true;
  // Weight of a foot skating loss among the kinematic losses (0: off): the
  // horizontal motion of each foot's ankle and toe tip from the last history
  // frame to the prediction, where the capture has that foot planted. The
  // shipped model is trained with 0.1 (docs/results.md section 4); at 1 it
  // cut skating by a third and cost 11.6 deg of joint angle (section 2).
  double skate_loss_weight = 0;
  bool rollout = true;
  bool crouch_variants = true;
  // Clips whose path contains any of these are validation clips, never
  // trained on (a whole subject or skeleton family held out).
  std::vector<std::string> hold_out;
  bool resume = false;
  bool quiet = false;  // no progress bar
};

struct TrainingResult {
  std::shared_ptr<Model> model;
  double final_train_loss = 0;
  double final_validation_loss = 0;
  double final_validation_com_cm = -1;  // teacher-forced, poise preset; -1: not measured
  double seconds = 0;
  int resumed_from_epoch = 0;  // epochs already done in the checkpoint (0: a fresh start)
  std::vector<std::string> validation_clips;
};

// The process-wide settings training wants, made once by the program before
// Train (the `poise train` command does): LibTorch's intra-op threads
// (`threads`, at least 1) and, with glibc, malloc thresholds that keep the
// batches' large blocks in the heap.
void SetUpTrainingProcess(int threads);

// Trains and writes the model (after every epoch, so an interrupted run keeps
// its last epoch; with resume, continues from OUTPUT.ckpt). Deterministic for
// a given seed and thread count. Throws std::runtime_error with a reason, and
// std::logic_error when LibTorch does not run options.threads threads (call
// SetUpTrainingProcess first).
TrainingResult Train(const TrainingOptions& options);

}  // namespace poise
