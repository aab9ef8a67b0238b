#include <iostream>

#include "commands.h"
#include "poise/eval/gait_evaluation.h"
#include "poise/io/bvh_files.h"

namespace poise::cli {

void AddReferenceCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app = root.add_subcommand(
      "reference",
      "Measure captured gait (skating per kind, steps per metre by speed) for the gait bars");
  struct Args {
    std::vector<std::string> inputs;
    std::string output;
  };
  auto a = std::make_shared<Args>();
  app->add_option("FILES_OR_DIRS", a->inputs, "captured BVH clips or folders (with manifest.csv)")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("-o,--output", a->output, "JSON file to write")->required();
  commands->push_back({app, [a] {
                         const GaitReference r = BuildGaitReference(
                             FindBvhFiles(a->inputs),
                             [](const std::string& s) { std::cerr << s << "\n"; });
                         SaveGaitReference(r, a->output);
                         std::cout << "wrote " << a->output << ":";
                         for (const auto& [kind, v] : r.skating_cm_s) {
                           std::cout << " " << kind << " skating " << v << " cm/s ("
                                     << r.clips.at(kind) << " clips);";
                         }
                         std::cout << " steps per metre in " << r.steps.size() << " speed bins\n";
                       }});
}

}  // namespace poise::cli
