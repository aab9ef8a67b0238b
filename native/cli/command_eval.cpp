#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "default_model.h"
#include "poise/bvh_files.h"
#include "poise/evaluation.h"

namespace poise::cli {
namespace {

std::string Canonical(const std::string& path) {
  return std::filesystem::weakly_canonical(path).string();
}

// Held-out clips are stored relative to the training folder: a file is one of
// them when its path ends with one of those relative paths.
bool IsHeldOut(const std::vector<std::string>& held_out, const std::string& file) {
  const std::string path = Canonical(file);
  for (const std::string& rel : held_out) {
    if (path.size() > rel.size() && path.compare(path.size() - rel.size(), rel.size(), rel) == 0 &&
        path[path.size() - rel.size() - 1] == '/') {
      return true;
    }
  }
  return false;
}

}  // namespace

void AddEvalCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app = root.add_subcommand("eval",
                                      "Generate from each clip's COM and compare with the clip "
                                      "(teacher-forced and autoregressive)");
  struct Args {
    std::string model, paper_model, json;
    std::vector<std::string> inputs, baseline_data;
    bool held_out_only = false, ablations = false;
  };
  auto a = std::make_shared<Args>();
  app->add_option("FILES_OR_DIRS", a->inputs, "BVH clips or folders to evaluate")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("--model", a->model, "model to evaluate (default: the shipped model)");
  app->add_option("--paper-model", a->paper_model,
                  "a `paper` preset model to compare in the same run");
  app->add_option(
      "--baseline-data", a->baseline_data,
      "folders for the nearest-neighbour baseline (the model's validation clips are left out)");
  app->add_flag("--held-out-only", a->held_out_only, "evaluate only the model's validation clips");
  app->add_option("--json", a->json, "write every per-clip score as JSON");
  app->add_flag("--ablations", a->ablations,
                "also run the model with foot locking, without the COM constraint, without "
                "smoothing, with foot planting and with the constrained pose fed back");
  commands->push_back(
      {app, [a] {
         std::shared_ptr<const Model> model =
             Model::Load(a->model.empty() ? DefaultModelPath() : a->model);
         const std::vector<std::string> held_out = model->validation_clips();
         std::vector<std::unique_ptr<Method>> methods;
         methods.push_back(MakeModelMethod(model, model->preset() == "paper" ? "paper" : "poise"));
         if (a->ablations) {
           GeneratorOptions lock;
           lock.foot_locking = true;
           methods.push_back(MakeModelMethod(model, methods[0]->name() + " +foot-lock", lock));
           GeneratorOptions raw;
           raw.com_correction = 0;
           raw.smoothing_frames = 0;
           methods.push_back(MakeModelMethod(model, methods[0]->name() + " raw network", raw));
           GeneratorOptions unsmoothed;
           unsmoothed.smoothing_frames = 0;
           methods.push_back(
               MakeModelMethod(model, methods[0]->name() + " unsmoothed", unsmoothed));
           GeneratorOptions planted;
           planted.foot_planting = true;
           methods.push_back(MakeModelMethod(model, methods[0]->name() + " +foot-plant", planted));
           GeneratorOptions fed_back;
           fed_back.constrain_history = true;
           methods.push_back(
               MakeModelMethod(model, methods[0]->name() + " constrained history", fed_back));
         }
         if (!a->paper_model.empty()) {
           // The paper's network as published: no foot locking (it has no contacts),
           // and with the same COM constraint and smoothing as Poise, so the
           // comparison is of the networks; its raw output is measured too.
           auto paper = Model::Load(a->paper_model);
           methods.push_back(MakeModelMethod(paper, "paper"));
           GeneratorOptions raw;
           raw.com_correction = 0;
           raw.smoothing_frames = 0;
           methods.push_back(MakeModelMethod(paper, "paper raw network", raw));
         }
         if (!a->baseline_data.empty()) {
           std::vector<std::string> training;
           for (const std::string& f : FindBvhFiles(a->baseline_data)) {
             if (!IsHeldOut(held_out, f)) training.push_back(f);
           }
           std::cerr << "nearest-neighbour baseline over " << training.size()
                     << " training clips\n";
           methods.push_back(MakeNearestNeighbourMethod(training));
         }
         std::vector<std::string> files;
         for (const std::string& f : FindBvhFiles(a->inputs)) {
           if (!a->held_out_only || IsHeldOut(held_out, f)) files.push_back(f);
         }
         if (files.empty())
           throw std::runtime_error(
               "no clips to evaluate (with --held-out-only: none of the inputs is a validation "
               "clip of the model)");
         std::vector<ClipScore> scores;
         for (size_t i = 0; i < files.size(); ++i) {
           std::cerr << "[" << i + 1 << "/" << files.size() << "] " << files[i] << "\n";
           for (const auto& method : methods) {
             for (bool teacher : {true, false})
               scores.push_back(ScoreClip(*method, files[i], teacher));
           }
         }
         std::cout << ScoreTables(scores);
         if (!a->json.empty()) {
           std::ofstream out(a->json);
           out << ScoresJson(scores);
           if (!out) throw std::runtime_error(a->json + ": cannot write");
         }
       }});
}

}  // namespace poise::cli
