#include "poise/motion/contacts.h"

#include <algorithm>
#include <cmath>

#include "poise/rig/rig.h"

namespace poise {

std::vector<std::array<bool, 2>> DetectFootContacts(const std::vector<RigGlobalPose>& g,
                                                    const ContactRule& rule) {
  const size_t n = g.size();
  std::vector<std::array<bool, 2>> contacts(n, {false, false});
  for (size_t f = 0; f < n; ++f) {
    const size_t prev = f > 0 ? f - 1 : f, next = f + 1 < n ? f + 1 : f;
    const double per_second = RigClip::kFps / std::max<size_t>(1, next - prev);
    for (int side = 0; side < 2; ++side) {
      const int foot = side == 0 ? kLeftFoot : kRightFoot;
      for (FootPoint point : {FootPoint::kAnkle, FootPoint::kToe}) {
        const Eigen::Vector3d& p = FootPointPosition(g[f], foot, point);
        const Eigen::Vector3d v =
            (FootPointPosition(g[next], foot, point) - FootPointPosition(g[prev], foot, point)) *
            per_second;
        if (p.z() < rule.height && std::hypot(v.x(), v.y()) < rule.speed) {
          contacts[f][side] = true;
          break;
        }
      }
    }
  }
  return contacts;
}

}  // namespace poise
