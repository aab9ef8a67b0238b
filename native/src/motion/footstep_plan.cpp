#include "poise/motion/footstep_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "poise/measure/gait_metrics.h"
#include "poise/motion/com_constraint.h"
#include "poise/motion/contacts.h"
#include "poise/motion/gait_phase.h"
#include "poise/motion/leg_ik.h"
#include "poise/rig/center_of_mass.h"

namespace poise {
namespace {

constexpr double kFps = RigClip::kFps;
constexpr int kRounds = 12;  // legs onto the targets, root onto the COM

struct CadencePoint {
  double speed_m_s, steps_per_m;
};

// Captured cadence: native/paths/gait_reference.json (`poise reference
// ../shared/mocap`), its walk_bins from 0.5 to 1.7 m/s and its run_bins at
// 2.9 and 3.3-3.5 m/s, the steps per metre of steady windows. Between 1.7 and
// 2.9 m/s the captured bins are few and mixed (basketball plays, 1.4-1.9
// steps per metre at 2.1-2.5 m/s): the table runs through the lower half of
// them. Below the slowest captured walk (0.5 m/s) its step length is held.
constexpr CadencePoint kCadence[] = {
    {0.0, 2.92}, {0.5, 2.92}, {0.7, 2.68}, {0.9, 2.04}, {1.1, 1.89}, {1.3, 1.86}, {1.5, 1.74},
    {1.7, 1.65}, {2.0, 1.55}, {2.4, 1.35}, {2.9, 0.95}, {3.4, 0.79}, {4.5, 0.66},
};

double Smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

double MinimumJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The next phase at or after `phase` where the body stands in double stance:
// a touch-down plus kGaitSettle.
double NextSettle(double phase) {
  return std::ceil((phase - kGaitSettle) / 0.5 - 1e-9) * 0.5 + kGaitSettle;
}

Eigen::Quaterniond Yaw(double heading) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
}

// The last of a foot's stances (in time order, not overlapping, the first
// from frame 0) begun at or before `frame`: the one standing then, unless it
// has already lifted (frame >= its end).
const FootStance& LatestStance(const std::vector<FootStance>& stances, int frame) {
  const auto after = std::upper_bound(stances.begin(), stances.end(), frame,
                                      [](int f, const FootStance& s) { return f < s.begin; });
  return after == stances.begin() ? stances.front() : *(after - 1);
}

}  // namespace

double StepsPerMetre(double speed) {
  speed = std::max(0.0, speed);
  constexpr int n = sizeof(kCadence) / sizeof(kCadence[0]);
  if (speed >= kCadence[n - 1].speed_m_s) return kCadence[n - 1].steps_per_m;
  for (int i = 1; i < n; ++i) {
    if (speed <= kCadence[i].speed_m_s) {
      const double u =
          (speed - kCadence[i - 1].speed_m_s) / (kCadence[i].speed_m_s - kCadence[i - 1].speed_m_s);
      const double length =
          (1 - u) / kCadence[i - 1].steps_per_m + u / kCadence[i].steps_per_m;  // m per step
      return 1 / length;
    }
  }
  return kCadence[n - 1].steps_per_m;
}

FootstepBody FootstepBodyOf(const RigSkeleton& skeleton, const RigPose& standing) {
  const RigGlobalPose g = ForwardKinematics(skeleton, standing);
  const Eigen::Vector3d com = CenterOfMass(g);
  FootstepBody body;
  double height = 0;
  for (int side = 0; side < 2; ++side) {
    const int foot = side == 0 ? kLeftFoot : kRightFoot;
    body.ankle_offset[side] = (g.joint_positions[foot] - com).head<2>();
    body.foot_rotation[side] = g.rotations[foot];
    height += g.joint_positions[foot].z() - LowestFootPointHeight(g, foot);
  }
  body.ankle_height = height / 2;
  return body;
}

FootstepPlan PlanFootsteps(const std::vector<Eigen::Vector3d>& com,
                           const std::vector<double>& headings, const RigGlobalPose& start,
                           double start_phase, const FootstepBody& body, const FootstepOptions& o) {
  const int n = static_cast<int>(com.size());
  if (n == 0) throw std::invalid_argument("PlanFootsteps: the COM path is empty");
  if (static_cast<int>(headings.size()) != n) {
    throw std::invalid_argument("PlanFootsteps: " + std::to_string(headings.size()) +
                                " headings for " + std::to_string(n) + " COM samples");
  }
  // Speed of travel per frame (m/s), turning counted as travel.
  std::vector<double> speed(n, 0.0), travel(n, 0.0), step_scale(n, 1.0);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - 2), b = std::min(n - 1, f + 2);
    if (b == a) continue;
    const double dt = (b - a) / kFps;
    const Eigen::Vector2d velocity = (com[b] - com[a]).head<2>() / dt;
    travel[f] = velocity.norm();
    const double turn = std::abs(WrapAngle(headings[b] - headings[a])) / dt;
    speed[f] = std::hypot(travel[f], o.turn_metres_per_radian * turn);
    // Sideways and backwards the legs reach less far: shorter steps.
    if (travel[f] > 1e-6) {
      const Eigen::Vector2d facing(std::sin(headings[f]), -std::cos(headings[f]));
      const double along = velocity.dot(facing) / travel[f];
      step_scale[f] = 1 - o.sideways_step_shortening * (1 - along * along) -
                      o.backward_step_shortening * std::max(0.0, -along);
    }
  }
  FootstepPlan plan;
  plan.phase.assign(n, start_phase);
  double last_rate = 0;  // cycles/s
  for (int f = 1; f < n; ++f) {
    const double previous = plan.phase[f - 1];
    const double v = speed[f];
    if (v >= o.stop_speed) {
      last_rate = v * StepsPerMetre(v) / (2 * step_scale[f]);
      plan.phase[f] = previous + last_rate / kFps;
    } else {
      // Standing: finish the step under way, settle in double stance, hold.
      const double settle = NextSettle(previous);
      const double rate = std::max(last_rate, o.settle_rate);
      plan.phase[f] = std::min(settle, previous + rate / kFps);
    }
  }
  const double end_rate = n >= 2 ? (plan.phase[n - 1] - plan.phase[n - 2]) * kFps : 0;

  // The frame (fractional; beyond the clip by the last rate) where the phase
  // reaches `value`; +inf when it never does.
  auto frame_of = [&](double value) -> double {
    if (value <= plan.phase[0]) return 0;
    const auto it = std::lower_bound(plan.phase.begin(), plan.phase.end(), value);
    if (it != plan.phase.end()) return static_cast<double>(it - plan.phase.begin());
    if (end_rate <= 1e-9) return INFINITY;
    return (n - 1) + (value - plan.phase[n - 1]) / (end_rate / kFps);
  };
  auto com_at = [&](double frame) -> Eigen::Vector3d {
    if (frame <= 0) return com[0];
    if (frame >= n - 1) {
      const Eigen::Vector3d velocity =
          n >= 2 ? Eigen::Vector3d(com[n - 1] - com[n - 2]) : Eigen::Vector3d::Zero();
      return com[n - 1] + velocity * (frame - (n - 1));
    }
    const int i = static_cast<int>(frame);
    const double u = frame - i;
    return (1 - u) * com[i] + u * com[i + 1];
  };
  auto at_frame = [&](const std::vector<double>& v, double frame) {
    return v[std::clamp(static_cast<int>(std::lround(frame)), 0, n - 1)];
  };
  auto swing_fraction = [&](double v) {
    return o.walk_swing_fraction + (o.run_swing_fraction - o.walk_swing_fraction) *
                                       Smoothstep((v - o.run_from) / (o.run_to - o.run_from));
  };
  const int max_swing = std::max(2, static_cast<int>(std::lround(o.max_swing_s * kFps)));
  // A stance can only end once the clip has frames beyond it.
  const double horizon = (n - 1) + max_swing;

  std::array<bool, 2> airborne_start{false, false};
  for (int side = 0; side < 2; ++side) {
    const int foot = side == 0 ? kLeftFoot : kRightFoot;
    std::vector<FootStance>& stances = plan.stances[side];
    // A start foot off the floor (a bake continuing a walk mid-step) is not
    // dropped onto it: it stays where it is for the first frame, then swings
    // to its next foothold (or, when none comes, sets down under itself).
    FootStance first;
    first.begin = 0;
    first.end = n;
    first.ankle = start.joint_positions[foot];
    const double start_height = LowestFootPointHeight(start, foot);
    airborne_start[side] = start_height >= ContactRule{}.height;
    if (!airborne_start[side]) first.ankle.z() -= start_height;
    first.rotation = start.rotations[foot];
    stances.push_back(first);
    // Touch-downs: left on whole phases, right on halves, after the start.
    const double offset = side == 0 ? 0.0 : 0.5;
    double value = std::floor(plan.phase[0] - offset) + offset + 1;
    for (;; value += 1) {
      const double touch = frame_of(value);
      if (!(touch <= horizon)) break;
      const int touch_frame = static_cast<int>(std::ceil(touch - 1e-9));
      const double v_touch = at_frame(speed, touch);
      int lift = static_cast<int>(std::ceil(frame_of(value - swing_fraction(v_touch)) - 1e-9));
      const bool from_the_air = stances.size() == 1 && airborne_start[side];
      lift = from_the_air ? 1 : std::max(lift, touch_frame - max_swing);
      lift = std::min(lift, touch_frame - 2);
      lift = std::max(lift, stances.back().begin + 1);
      if (lift >= n) break;  // the clip ends before this foot lifts
      if (lift >= touch_frame) continue;
      stances.back().end = lift;
      FootStance s;
      s.begin = touch_frame;
      s.end = n;  // until the next lift-off
      // The foothold: the COM in the stance's middle (its next lift-off is
      // about a cycle on, less the swing), the standing ankle offset turned
      // to the facing there, narrowed while walking.
      const double next_touch = frame_of(value + 1);
      double next_lift = next_touch - swing_fraction(v_touch) * (next_touch - touch);
      if (!std::isfinite(next_lift)) next_lift = INFINITY;
      const double reference =
          0.5 * (touch + std::min({next_lift, touch + o.max_stance_reference * kFps}));
      const double v_ref = at_frame(travel, reference);
      const double width = 1 - (1 - o.walking_width) * std::min(1.0, v_ref / 0.6);
      const Eigen::Quaterniond yaw = Yaw(at_frame(headings, reference));
      const Eigen::Vector2d local(body.ankle_offset[side].x() * width, body.ankle_offset[side].y());
      const Eigen::Vector3d turned = yaw * Eigen::Vector3d(local.x(), local.y(), 0);
      // Never further ahead of the COM at touch-down than a walking foot
      // lands (about 0.6 of a step): a stop's last foothold is where the
      // body will stand, but the leg must reach it when it lands.
      Eigen::Vector3d c = com_at(reference);
      const Eigen::Vector3d at_touch = com_at(touch);
      const double ahead_limit = std::max(0.15, o.max_landing_reach / StepsPerMetre(v_touch));
      Eigen::Vector2d ahead = (c - at_touch).head<2>();
      if (ahead.norm() > ahead_limit) {
        ahead *= ahead_limit / ahead.norm();
        c.head<2>() = at_touch.head<2>() + ahead;
      }
      s.ankle = Eigen::Vector3d(c.x() + turned.x(), c.y() + turned.y(), body.ankle_height);
      s.rotation = (yaw * body.foot_rotation[side]).normalized();
      stances.push_back(s);
    }
    if (airborne_start[side] && stances.size() == 1 && n > 2) {
      FootStance down = first;
      down.begin = std::min(n - 1, max_swing / 2 + 1);
      down.ankle.z() -= start_height;
      stances.front().end = 1;
      stances.push_back(down);
    }
  }

  // The feet never cross: a new foothold stays at least closest_feet of the
  // standing spread to its own side of the foot standing when it lands (a
  // sidestep's trailing foot closes in; it does not pass the leading one).
  {
    const double gap =
        o.closest_feet * std::abs(body.ankle_offset[0].x() - body.ankle_offset[1].x());
    struct Landing {
      int side;
      size_t index;
    };
    std::vector<Landing> order;
    for (int side = 0; side < 2; ++side) {
      for (size_t k = 1; k < plan.stances[side].size(); ++k) order.push_back({side, k});
    }
    std::sort(order.begin(), order.end(), [&](const Landing& a, const Landing& b) {
      return plan.stances[a.side][a.index].begin < plan.stances[b.side][b.index].begin;
    });
    for (const Landing& l : order) {
      FootStance& s = plan.stances[l.side][l.index];
      const std::vector<FootStance>& other = plan.stances[1 - l.side];
      const FootStance* standing = &LatestStance(other, s.begin);
      const Eigen::Vector3d left_axis = Yaw(at_frame(headings, s.begin)) * Eigen::Vector3d::UnitX();
      const double sign = l.side == 0 ? 1.0 : -1.0;  // towards this foot's own side
      const double apart = sign * (s.ankle - standing->ankle).dot(left_axis);
      if (apart < gap) s.ankle += sign * (gap - apart) * left_axis;
    }
  }

  // A stance foot lifts at the latest when the COM has gone on so far that
  // the leg would stretch (the first stance from standing lasts half a step
  // longer than a walking one), once the other foot stands.
  for (int side = 0; side < 2; ++side) {
    std::vector<FootStance>& stances = plan.stances[side];
    const std::vector<FootStance>& other = plan.stances[1 - side];
    for (size_t k = 0; k + 1 < stances.size(); ++k) {
      FootStance& s = stances[k];
      for (int f = s.begin + 1; f < std::min(s.end, n); ++f) {
        const double limit = std::max(0.25, o.max_stride_reach / StepsPerMetre(travel[f]));
        if ((com[f] - s.ankle).head<2>().norm() <= limit) continue;
        if (f >= LatestStance(other, f).end) continue;  // the other foot is in the air
        s.end = std::max(f, stances[k + 1].begin - 2 * max_swing);
        break;
      }
    }
  }

  // Per-frame targets: stances held, swings interpolated; a start foot off
  // the floor is not planted.
  plan.ankle.resize(n);
  plan.rotation.resize(n);
  plan.planted.resize(n);
  for (int side = 0; side < 2; ++side) {
    const std::vector<FootStance>& stances = plan.stances[side];
    size_t k = 0;
    for (int f = 0; f < n; ++f) {
      while (k + 1 < stances.size() && f >= stances[k + 1].begin) ++k;
      const FootStance& s = stances[k];
      if (f < s.end || k + 1 == stances.size()) {
        plan.ankle[f][side] = s.ankle;
        plan.rotation[f][side] = s.rotation;
        plan.planted[f][side] = !(k == 0 && airborne_start[side]);
        continue;
      }
      const FootStance& next = stances[k + 1];
      const double from = s.end - 1, to = next.begin;
      const double u = (f - from) / (to - from);
      const double w = MinimumJerk(u);
      const double length = (next.ankle - s.ankle).head<2>().norm();
      const double v = at_frame(travel, 0.5 * (from + to));
      const double base = v >= o.run_from ? 0.14 + 0.04 * (v - 2.0) : 0.06 + 0.03 * v;
      const double lift = base * std::clamp(length / 0.3, 0.3, 1.0);
      // A walking foot rolls off and sets down softly (sin^2); a running one
      // springs off and lands (sin), so the flight shows.
      const double running = Smoothstep((v - o.run_from) / (o.run_to - o.run_from));
      const double arc = std::sin(M_PI * u);
      plan.ankle[f][side] = s.ankle + w * (next.ankle - s.ankle);
      plan.ankle[f][side].z() += lift * ((1 - running) * arc * arc + running * arc);
      plan.rotation[f][side] = s.rotation.slerp(w, next.rotation).normalized();
      plan.planted[f][side] = false;
    }
  }
  return plan;
}

namespace {

// How far ahead of the hip (a fraction of the leg's reach) a swinging foot no
// longer rises onto its toes.
constexpr double kLeadingFootFade = 0.2;

// Rises onto the toes: when `ankle` is out of the leg's reach from `hip`, the
// foot pitches about its toe end (kept where it is) until the ankle is
// within reach, or as far as brings the ankle nearest the hip (75 degrees at
// most). Returns how far the ankle is still out of reach.
//
// A planted foot rises wherever rising brings its ankle nearer (a trailing
// foot pushing off, a body keyed too high, a long step landing). A swinging
// foot rises only under or behind the hip (lifting into its swing): the
// steepest pitch allowed falls from 75 degrees with the ankle under the hip
// to none with it a fifth of the reach ahead, so that a foot reaching
// forward to land stays as the plan turns it, and one passing under the hip
// turns continuously. (Before, a leading swing foot out of reach rose too,
// and the pitch jumped to 75 degrees in one frame wherever no pitch brought
// it within reach: the foot pointed at the floor until it landed.)
double RiseOntoToes(const Eigen::Vector3d& hip, double reach, const Eigen::Vector3d& toe_local,
                    bool planted, Eigen::Vector3d* ankle, Eigen::Quaterniond* rotation) {
  const double flat_excess = (*ankle - hip).norm() - reach;
  if (flat_excess <= 0) return 0;
  const Eigen::Vector3d flat_ankle = *ankle;
  const Eigen::Quaterniond flat_rotation = *rotation;
  const Eigen::Vector3d toe = flat_ankle + flat_rotation * toe_local;
  Eigen::Vector3d forward = toe - flat_ankle;
  forward.z() = 0;
  if (forward.norm() < 1e-6) return 0;
  forward.normalize();
  // Rotating about this axis lifts the ankle, which is behind the toe.
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(forward).normalized();
  auto ankle_at = [&](double angle) {
    return Eigen::Vector3d(toe + Eigen::AngleAxisd(angle, axis) * (flat_ankle - toe));
  };
  auto distance_at = [&](double angle) { return (ankle_at(angle) - hip).norm(); };
  // Only where rising brings the ankle nearer the hip (a trailing foot, or
  // one under a COM keyed too high); a foot far out in front lands on its
  // heel.
  if (distance_at(5 * M_PI / 180) >= flat_excess + reach) return 0;
  double steepest = 75 * M_PI / 180;
  if (!planted) {
    Eigen::Vector3d from_hip = flat_ankle - hip;
    from_hip.z() = 0;
    steepest *= std::clamp(1.0 - from_hip.dot(forward) / (kLeadingFootFade * reach), 0.0, 1.0);
    if (steepest <= 0) return flat_excess;
  }
  // The ankle turns on a circle about the toe, so its squared distance from
  // the hip is c - 2 h.v(pitch) (h the hip and v the ankle from the toe): least
  // at the pitch atan2(h.(axis x v), h.v), v taken square to the axis. No
  // steeper than that one, which keeps the pitch continuous where no pitch
  // reaches.
  const Eigen::Vector3d from_toe = hip - toe;
  Eigen::Vector3d ankle_from_toe = flat_ankle - toe;
  ankle_from_toe -= ankle_from_toe.dot(axis) * axis;
  const double nearest =
      std::clamp(std::atan2(from_toe.dot(axis.cross(ankle_from_toe)), from_toe.dot(ankle_from_toe)),
                 0.0, steepest);
  // The smallest pitch up to it (bisection, continuous so that the COM
  // rounds below converge) that brings the ankle within reach.
  double low = 0, high = nearest;
  const double excess = distance_at(high) - reach;
  if (excess <= 0) {
    for (int i = 0; i < 24; ++i) {
      const double mid = 0.5 * (low + high);
      (distance_at(mid) <= reach ? high : low) = mid;
    }
  }
  *ankle = ankle_at(high);
  *rotation = (Eigen::Quaterniond(Eigen::AngleAxisd(high, axis)) * flat_rotation).normalized();
  return std::max(0.0, excess);
}

// How far the leg of `upleg` reaches (the IK keeps 0.5% of slack).
double Reach(const RigSkeleton& skeleton, int upleg) {
  return 0.995 * (skeleton.BoneLength(upleg) + skeleton.BoneLength(upleg + 1));
}

}  // namespace

FootstepStats FollowFootsteps(const FootstepPlan& plan, RigClip* clip) {
  const int n = clip->frame_count();
  if (static_cast<int>(plan.ankle.size()) != n) {
    throw std::invalid_argument("FollowFootsteps: a plan of " + std::to_string(plan.ankle.size()) +
                                " frames for a clip of " + std::to_string(n));
  }
  const RigSkeleton& skeleton = clip->skeleton;
  FootstepStats stats;
  for (int side = 0; side < 2; ++side) {
    stats.steps += std::max(0, static_cast<int>(plan.stances[side].size()) - 1);
  }
  RigGlobalPose g;
  for (int f = 0; f < n; ++f) {
    RigPose& pose = clip->poses[f];
    const RigGlobalPose input = ForwardKinematics(skeleton, pose);  // the network's legs
    const Eigen::Vector3d com = CenterOfMass(input);
    std::array<Eigen::Vector3d, 2> ankle = plan.ankle[f];
    std::array<Eigen::Quaterniond, 2> rotation = plan.rotation[f];
    for (int round = 0; round < kRounds; ++round) {
      ForwardKinematics(skeleton, pose, &g);
      // A foot out of reach rises onto its toes where that brings it in: a
      // trailing stance foot pushing off, the same foot as it lifts into its
      // swing, a long step landing toe first. Decided in the first two
      // rounds (the root has then nearly found the COM) and kept: a choice
      // that changed every round could flip between two poses and never
      // settle.
      if (round < 2) {
        std::array<double, 2> beyond{0, 0};
        for (int side = 0; side < 2; ++side) {
          const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
          const int foot = upleg + 2;
          ankle[side] = plan.ankle[f][side];
          rotation[side] = plan.rotation[f][side];
          const Eigen::Vector3d toe_local =
              g.rotations[foot].conjugate() * (g.tail_positions[foot] - g.joint_positions[foot]);
          beyond[side] = RiseOntoToes(g.joint_positions[upleg], Reach(skeleton, upleg), toe_local,
                                      plan.planted[f][side], &ankle[side], &rotation[side]);
        }
        // Both feet beyond their toes' reach: the body is in the air (a
        // jump, a COM keyed far too high). Over 2 cm more of height the legs
        // become the network's own, relative to the hips, with the feet
        // drawn up by as much again as the hips are out of reach (a jumper's
        // knees bend in the air).
        const double airborne = std::min(beyond[0], beyond[1]);
        const double own = std::min(1.0, airborne / 0.02);
        for (int side = 0; own > 0 && side < 2; ++side) {
          const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
          const Eigen::Vector3d network =
              g.joint_positions[upleg] +
              (input.joint_positions[upleg + 2] - input.joint_positions[upleg]) +
              Eigen::Vector3d(0, 0, airborne);
          ankle[side] += own * (network - ankle[side]);
          rotation[side] = rotation[side].slerp(own, input.rotations[upleg + 2]).normalized();
        }
      }
      for (int side = 0; side < 2; ++side) {
        const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
        const int foot = upleg + 2;
        const double reach = Reach(skeleton, upleg);
        const Eigen::Vector3d& hip = g.joint_positions[upleg];
        // A target out of reach is brought onto the sphere the leg reaches
        // (the leg points at it): the IK is then continuous in the hip's
        // position, so the COM rounds converge.
        Eigen::Vector3d target = ankle[side];
        const double distance = (target - hip).norm();
        if (distance > reach) target = hip + (target - hip) * (reach / distance);
        SolveLegIk(skeleton, upleg, target, &pose);
        const RigGlobalPose solved = ForwardKinematics(skeleton, pose);
        pose.local_rotations[foot] =
            (solved.rotations[upleg + 1].conjugate() * rotation[side]).normalized();
      }
      // A foot never ends below the floor: a target out of reach pitched on
      // its toes, or a leg drawn towards the network's own, can put the toe
      // under it (by up to 2 cm, a COM keyed 2 cm above standing). A foot on
      // the floor to within a millimetre is left alone: re-solving it every
      // round would keep the rounds from settling.
      ForwardKinematics(skeleton, pose, &g);
      if (std::min(LowestFootPointHeight(g, kLeftFoot), LowestFootPointHeight(g, kRightFoot)) <
          -1e-3) {
        LiftFeetOntoFloor(skeleton, &pose);
      }
      const Eigen::Vector3d gap = com - CenterOfMass(skeleton, pose);
      if (gap.norm() < 5e-4 || round + 1 == kRounds) break;
      pose.root_position += gap;
    }
    ForwardKinematics(skeleton, pose, &g);
    bool unreached = false;
    for (int side = 0; side < 2; ++side) {
      const int foot = side == 0 ? kLeftFoot : kRightFoot;
      if (plan.planted[f][side] && LowestFootPointHeight(g, foot) >= kGaitContactHeight) {
        unreached = true;
      }
    }
    if (unreached) stats.unreached.push_back(f);
  }
  return stats;
}

}  // namespace poise
