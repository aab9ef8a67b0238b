#include "poise/motion/bake.h"

#include <stdexcept>

#include "poise/measure/motion_metrics.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise {

BakeResult Bake(std::shared_ptr<const Model> model, const BakeRequest& request) {
  if (!model) throw std::invalid_argument("a bake needs a model");
  if (!request.teacher.empty() && !request.seed.empty()) {
    throw std::invalid_argument(
        "a bake takes a seed (where it starts) or a teacher (the true poses of every frame), "
        "not both");
  }
  BakeResult result;
  result.clip.skeleton = model->skeleton();
  if (request.teacher.empty()) {
    result.clip.poses = GenerateMotion(model, request.com_path, request.headings, request.seed,
                                       request.options, request.progress, &result.stats);
    result.contacts = result.stats.planted;
  } else {
    result.clip.poses = GenerateTeacherForced(model, request.com_path, request.teacher,
                                              request.options, &result.stats);
  }
  const std::vector<RigGlobalPose> posed = PosedTrack(result.clip);
  const std::vector<Eigen::Vector3d> com = CenterOfMassTrack(posed);
  result.gait = MeasureGait(result.clip, posed, com);
  result.moving_speed_m_s = MovingSpeed(request.com_path);
  ComTrackingError(com, request.com_path, &result.com_error_mean_m, &result.com_error_max_m);
  return result;
}

}  // namespace poise
