#include <iostream>

#include "commands.h"
#include "poise/learn/training.h"

namespace poise::cli {

void AddTrainCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app =
      root.add_subcommand("train", "Train a model on folders of BVH files (LibTorch, CPU)");
  auto o = std::make_shared<TrainingOptions>();
  app->add_option("DIR", o->folders, "folders (or files) of BVH clips, any supported skeleton")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("-o,--output", o->output, "model file to write (OUTPUT.ckpt: resumable state)")
      ->required();
  app->add_option("--preset", o->preset, "network: poise (default) or paper")
      ->check(CLI::IsMember({"poise", "paper"}));
  app->add_option("--epochs", o->epochs, "epochs (default: the preset's)")
      ->check(CLI::PositiveNumber);
  app->add_option("--threads", o->threads, "CPU threads (default 2)")->check(CLI::PositiveNumber);
  app->add_option("--seed", o->seed,
                  "random seed: split, initial weights, sample order (default 1)");
  app->add_option("--history", o->history,
                  "frames of history H (default 90, at least 72 for the three convolutions)")
      ->check(CLI::Range(72, 300));
  app->add_option("--samples-per-epoch", o->samples_per_epoch,
                  "cap on samples per epoch (default: all)");
  app->add_option("--com-offsets", o->com_offsets,
                  "poise preset: frames ahead whose COM is an input, comma-separated "
                  "(default 0,2,...,20,24,28,32,40,50)")
      ->delimiter(',');
  app->add_flag("!--no-kinematic-loss", o->kinematic_loss,
                "ablation: train the poise preset without its position and COM losses");
  app->add_option("--skate-loss-weight", o->skate_loss_weight,
                  "weight of a foot skating loss (poise preset; default 0, off; the shipped model "
                  "uses 0.1)")
      ->check(CLI::Range(0.0, 100.0));
  app->add_flag("!--no-rollout", o->rollout,
                "ablation: train the poise preset on captured histories only");
  app->add_flag("!--no-crouch-variants", o->crouch_variants,
                "ablation: no synthetic crouch variants in the data set");
  app->add_option(
      "--hold-out", o->hold_out,
      "keep every clip whose path contains this text out of training (a subject or "
      "a skeleton family, e.g. cmu_subject69/), to measure unseen subjects; repeatable");
  app->add_flag("--resume", o->resume, "continue from OUTPUT.ckpt");
  app->add_flag("-q,--quiet", o->quiet, "no progress output");
  commands->push_back({app, [o] {
                         SetUpTrainingProcess(o->threads);
                         const TrainingResult r = Train(*o);
                         std::cout << "wrote " << o->output << " in " << r.seconds
                                   << " s: train loss " << r.final_train_loss
                                   << ", validation loss " << r.final_validation_loss;
                         if (r.final_validation_com_cm >= 0) {
                           std::cout << ", validation COM error " << r.final_validation_com_cm
                                     << " cm";
                         }
                         std::cout << " (" << r.validation_clips.size() << " validation clips)\n";
                       }});
}

}  // namespace poise::cli
