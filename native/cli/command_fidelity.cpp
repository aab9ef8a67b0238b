// `poise fidelity DIR...`: retargets every BVH below the given folders and
// prints the rig-vs-source joint position error per skeleton family.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "commands.h"
#include "poise/io/bvh_files.h"

namespace poise::cli {
namespace {

struct FamilyStats {
  int clips = 0;
  long frames = 0;
  long frames_over_3cm = 0;
  double weighted_mean = 0;  // sum of mean error x frames
  double max_error = 0;
  std::string worst_clip;
};

}  // namespace

void AddFidelityCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app = root.add_subcommand(
      "fidelity",
      "Retarget every BVH under the folders; print joint position error per skeleton family");
  auto paths = std::make_shared<std::vector<std::string>>();
  app->add_option("PATHS", *paths, "BVH files or folders")->required()->check(CLI::ExistingPath);
  commands->push_back(
      {app, [paths] {
         std::map<std::string, FamilyStats> families;
         int failures = 0;
         const auto files = FindBvhFiles(*paths);
         for (size_t i = 0; i < files.size(); ++i) {
           if (isatty(2))
             std::fprintf(stderr, "\r[%zu/%zu] %-60.60s", i + 1, files.size(), files[i].c_str());
           try {
             const RetargetResult r = LoadRigClip(files[i]);
             FamilyStats& s = families[r.report.map.family];
             ++s.clips;
             s.frames += r.report.source_frames;
             s.frames_over_3cm += r.report.frames_over_3cm;
             s.weighted_mean += r.report.mean_joint_error_m * r.report.source_frames;
             if (r.report.max_joint_error_m > s.max_error) {
               s.max_error = r.report.max_joint_error_m;
               s.worst_clip = files[i] + " (" + RigJointName(r.report.worst_joint) + ")";
             }
           } catch (const std::exception& e) {
             ++failures;
             std::cerr << "\n" << files[i] << ": " << e.what() << "\n";
           }
         }
         std::fprintf(stderr, "\n");
         std::printf(
             "| family | clips | frames | mean error (cm) | max error (cm) | frames > 3 cm | worst "
             "clip |\n");
         std::printf("|---|---|---|---|---|---|---|\n");
         for (const auto& [family, s] : families) {
           std::printf("| %s | %d | %ld | %.3f | %.3f | %.2f%% | %s |\n", family.c_str(), s.clips,
                       s.frames, 100 * s.weighted_mean / std::max(1L, s.frames), 100 * s.max_error,
                       100.0 * s.frames_over_3cm / std::max(1L, s.frames), s.worst_clip.c_str());
         }
         std::printf("%zu files, %d failed\n", files.size(), failures);
         if (failures)
           throw std::runtime_error(std::to_string(failures) + " file(s) failed to retarget");
       }});
}

}  // namespace poise::cli
