#include "gait_track.h"

#include <fstream>
#include <stdexcept>

#include "poise/measure/gait_metrics.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise::cli {

void WriteGaitTrack(const RigClip& clip, const std::string& path) {
  std::ofstream out(path);
  out << "time,com_x,com_y,com_z,left_x,left_y,left_z,left_contact,right_x,right_y,right_z,"
         "right_contact\n";
  const auto com = CenterOfMassTrack(clip);
  const auto contacts = GaitContacts(clip);
  for (int f = 0; f < clip.frame_count(); ++f) {
    const RigGlobalPose g = ForwardKinematics(clip.skeleton, clip.poses[f]);
    out << f / RigClip::kFps << "," << com[f].x() << "," << com[f].y() << "," << com[f].z();
    for (int side = 0; side < 2; ++side) {
      const int foot = side == 0 ? kLeftFoot : kRightFoot;
      const Eigen::Vector3d& p = FootPointPosition(g, foot, LowestFootPoint(g, foot));
      out << "," << p.x() << "," << p.y() << "," << p.z() << "," << (contacts[f][side] ? 1 : 0);
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace poise::cli
