#include "poise/motion/foot_planting.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "poise/motion/com_constraint.h"
#include "poise/motion/leg_ik.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

constexpr int kPlantingRounds = 8;

struct Contact {
  int begin = 0, end = 0;  // frames [begin, end)
  Eigen::Vector3d ankle{0, 0, 0};
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // foot, world
};

// Horizontal speed (m/s) of the lowest point of `foot` at frame f, following
// the same point (ankle or toe) over the neighbouring frames.
double LowestPointSpeed(const std::vector<RigGlobalPose>& g, int foot, int f) {
  const int n = static_cast<int>(g.size());
  if (n < 2) return 0;
  const FootPoint point = LowestFootPoint(g[f], foot);
  const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
  return (FootPointPosition(g[b], foot, point) - FootPointPosition(g[a], foot, point))
             .head<2>()
             .norm() *
         RigClip::kFps / (b - a);
}

std::vector<Contact> FindContacts(const std::vector<RigGlobalPose>& g, int side,
                                  const std::vector<std::array<bool, 2>>& detected,
                                  const std::vector<Eigen::Vector2d>& contacts,
                                  const FootPlantingOptions& o) {
  const int foot = side == 0 ? kLeftFoot : kRightFoot;
  const int n = static_cast<int>(g.size());
  std::vector<double> speed(n);
  std::vector<char> in(n);
  for (int f = 0; f < n; ++f) {
    speed[f] = LowestPointSpeed(g, foot, f);
    const bool said = !contacts.empty() && contacts[f][side] > 0.5 &&
                      LowestFootPointHeight(g[f], foot) < o.contact.height;
    in[f] = detected[f][side] || said;
  }
  // Close short gaps between two contact frames.
  for (int f = 0; f < n;) {
    if (in[f]) {
      ++f;
      continue;
    }
    int g_end = f;
    while (g_end < n && !in[g_end]) ++g_end;
    if (f > 0 && g_end < n && g_end - f <= o.max_gap)
      std::fill(in.begin() + f, in.begin() + g_end, 1);
    f = g_end;
  }
  // Runs of contact frames, and where each one's lowest foot point stood.
  struct Run {
    int begin, end;
    Eigen::Vector2d point;
  };
  std::vector<Run> runs;
  for (int f = 0; f < n;) {
    if (!in[f]) {
      ++f;
      continue;
    }
    Run r{f, f, Eigen::Vector2d::Zero()};
    while (f < n && in[f]) {
      r.point += FootPointPosition(g[f], foot, LowestFootPoint(g[f], foot)).head<2>();
      ++f;
    }
    r.end = f;
    r.point /= r.end - r.begin;
    // A foot that comes back down where it stood has not stepped (a tap, or
    // a heel or toe grazing the floor): one contact, held through it.
    if (!runs.empty() && r.begin - runs.back().end <= o.max_tap_frames &&
        (r.point - runs.back().point).norm() < o.max_tap_distance) {
      runs.back().end = r.end;
      continue;
    }
    runs.push_back(r);
  }
  std::vector<Contact> out;
  for (const Run& r : runs) {
    if (r.end - r.begin < o.min_contact_frames) continue;
    Contact c;
    c.begin = r.begin;
    c.end = r.end;
    int stillest = -1, count = 0;
    Eigen::Vector2d mean(0, 0);
    for (int k = c.begin; k < c.end; ++k) {
      if (!in[k]) continue;
      if (stillest < 0 || speed[k] < speed[stillest]) stillest = k;
      mean += g[k].joint_positions[foot].head<2>();
      ++count;
    }
    mean /= count;
    // The held foot stands on the floor: its stillest frame's pose, lowered
    // (or raised) until its lowest point is at z = 0.
    c.ankle = Eigen::Vector3d(
        mean.x(), mean.y(),
        g[stillest].joint_positions[foot].z() - LowestFootPointHeight(g[stillest], foot));
    c.rotation = g[stillest].rotations[foot];
    out.push_back(c);
  }
  return out;
}

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// How much of contact c holds frame f: 1 inside, easing to 0 over `blend`
// frames on either side.
double HoldWeight(const Contact& c, int f, int blend) {
  if (f >= c.begin && f < c.end) return 1;
  const int away = f < c.begin ? c.begin - f : f - (c.end - 1);
  return Smoothstep(1.0 - static_cast<double>(away) / (blend + 1));
}

}  // namespace

FootPlantingStats PlantFootContacts(RigClip* clip, const std::vector<Eigen::Vector2d>& contacts,
                                    const FootPlantingOptions& options) {
  const int n = clip->frame_count();
  if (!contacts.empty() && static_cast<int>(contacts.size()) != n) {
    throw std::invalid_argument("PlantFootContacts: " + std::to_string(contacts.size()) +
                                " contact samples for " + std::to_string(n) + " frames");
  }
  const RigSkeleton& skeleton = clip->skeleton;
  std::vector<RigGlobalPose> g(n);
  for (int f = 0; f < n; ++f) ForwardKinematics(skeleton, clip->poses[f], &g[f]);

  FootPlantingStats stats;
  // Per side and frame: the held ankle and foot rotation, and the weight.
  struct Hold {
    double weight = 0;
    Eigen::Vector3d ankle{0, 0, 0};
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  };
  std::vector<std::array<Hold, 2>> holds(n);
  const std::vector<std::array<bool, 2>> detected = DetectFootContacts(g, options.contact);
  stats.held.assign(n, {false, false});
  for (int side = 0; side < 2; ++side) {
    const std::vector<Contact> found = FindContacts(g, side, detected, contacts, options);
    stats.contacts += static_cast<int>(found.size());
    for (const Contact& c : found) {
      for (int f = c.begin; f < c.end; ++f) stats.held[f][side] = true;
      const int from = std::max(0, c.begin - options.blend_frames);
      const int to = std::min(n, c.end + options.blend_frames);
      for (int f = from; f < to; ++f) {
        const double w = HoldWeight(c, f, options.blend_frames);
        Hold& h = holds[f][side];
        if (w <= h.weight) continue;
        h.weight = w;
        h.ankle = c.ankle;
        h.rotation = c.rotation;
      }
    }
  }

  for (int f = 0; f < n; ++f) {
    if (holds[f][0].weight <= 0 && holds[f][1].weight <= 0) continue;
    RigPose& pose = clip->poses[f];
    const Eigen::Vector3d com = CenterOfMass(skeleton, pose);
    // Legs to the holds, the root to the COM, until the COM is back within
    // half a millimetre (each round leaves about a third of the gap).
    for (int round = 0; round < kPlantingRounds; ++round) {
      for (int side = 0; side < 2; ++side) {
        const Hold& h = holds[f][side];
        if (h.weight <= 0) continue;
        const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
        const int foot = upleg + 2;
        const Eigen::Vector3d target =
            g[f].joint_positions[foot] + h.weight * (h.ankle - g[f].joint_positions[foot]);
        const Eigen::Quaterniond rotation = g[f].rotations[foot].slerp(h.weight, h.rotation);
        SolveLegIk(skeleton, upleg, target, &pose);
        const RigGlobalPose solved = ForwardKinematics(skeleton, pose);
        pose.local_rotations[foot] =
            (solved.rotations[upleg + 1].conjugate() * rotation).normalized();
      }
      // Moving the root may have pushed a free foot into the floor.
      LiftFeetOntoFloor(skeleton, &pose);
      const Eigen::Vector3d gap = com - CenterOfMass(skeleton, pose);
      if (gap.norm() < 5e-4 || round + 1 == kPlantingRounds) break;
      pose.root_position += gap;
    }
  }
  return stats;
}

}  // namespace poise
