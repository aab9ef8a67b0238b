#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <unistd.h>

#include "commands.h"
#include "default_model.h"
#include "poise/evaluation.h"

namespace poise::cli {
namespace {

std::string Canonical(const std::string& path) {
  return std::filesystem::weakly_canonical(path).string();
}

std::vector<std::string> ListBvh(const std::vector<std::string>& roots) {
  std::vector<std::string> files;
  for (const std::string& root : roots) {
    if (std::filesystem::is_regular_file(root)) {
      files.push_back(root);
      continue;
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

void AddEvalCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app = root.add_subcommand(
      "eval", "Generate from each clip's COM and compare with the clip (teacher-forced and autoregressive)");
  struct Args {
    std::string model, paper_model, json;
    std::vector<std::string> inputs, baseline_data;
    bool held_out_only = false;
  };
  auto a = std::make_shared<Args>();
  app->add_option("FILES_OR_DIRS", a->inputs, "BVH clips or folders to evaluate")->required()->check(CLI::ExistingPath);
  app->add_option("--model", a->model, "model to evaluate (default: the shipped model)");
  app->add_option("--paper-model", a->paper_model, "a `paper` preset model to compare in the same run");
  app->add_option("--baseline-data", a->baseline_data,
                  "folders for the nearest-neighbour baseline (the model's validation clips are left out)");
  app->add_flag("--held-out-only", a->held_out_only, "evaluate only the model's validation clips");
  app->add_option("--json", a->json, "write every per-clip score as JSON");
  commands->push_back({app, [a] {
    std::shared_ptr<const Model> model = Model::Load(a->model.empty() ? DefaultModelPath() : a->model);
    std::set<std::string> held_out;
    for (const std::string& c : model->validation_clips()) held_out.insert(Canonical(c));
    std::vector<std::unique_ptr<Method>> methods;
    methods.push_back(MakeModelMethod(model, model->preset() == "paper" ? "paper" : "poise"));
    if (!a->paper_model.empty()) methods.push_back(MakeModelMethod(Model::Load(a->paper_model), "paper"));
    if (!a->baseline_data.empty()) {
      std::vector<std::string> training;
      for (const std::string& f : ListBvh(a->baseline_data)) {
        if (!held_out.count(Canonical(f))) training.push_back(f);
      }
      std::cerr << "nearest-neighbour baseline over " << training.size() << " training clips\n";
      methods.push_back(MakeNearestNeighbourMethod(training));
    }
    std::vector<std::string> files;
    for (const std::string& f : ListBvh(a->inputs)) {
      if (!a->held_out_only || held_out.count(Canonical(f))) files.push_back(f);
    }
    if (files.empty()) throw std::runtime_error("no clips to evaluate (with --held-out-only: none of the inputs is a validation clip of the model)");
    std::vector<ClipScore> scores;
    for (size_t i = 0; i < files.size(); ++i) {
      std::cerr << "[" << i + 1 << "/" << files.size() << "] " << files[i] << "\n";
      for (const auto& method : methods) {
        for (bool teacher : {true, false}) scores.push_back(ScoreClip(*method, files[i], teacher));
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
