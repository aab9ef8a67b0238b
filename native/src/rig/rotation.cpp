#include "poise/rig/rotation.h"

#include <Eigen/SVD>
#include <cmath>

namespace poise {
namespace {

constexpr double kPi = 3.14159265358979323846;

// +90 degrees about X maps BVH's Y up onto Blender's Z up.
const Eigen::Quaterniond& BvhToBlenderRotation() {
  static const Eigen::Quaterniond r(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
  return r;
}

}  // namespace

Eigen::Vector3d BvhToBlender(const Eigen::Vector3d& v) { return {v.x(), -v.z(), v.y()}; }
Eigen::Vector3d BlenderToBvh(const Eigen::Vector3d& v) { return {v.x(), v.z(), -v.y()}; }

Eigen::Quaterniond BvhToBlender(const Eigen::Quaterniond& q) {
  return (BvhToBlenderRotation() * q * BvhToBlenderRotation().conjugate()).normalized();
}

Eigen::Quaterniond BlenderToBvh(const Eigen::Quaterniond& q) {
  return (BvhToBlenderRotation().conjugate() * q * BvhToBlenderRotation()).normalized();
}

Eigen::Quaterniond AxisRotation(int axis, double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kPi / 180.0, Eigen::Vector3d::Unit(axis)));
}

Eigen::Vector3d EulerDegrees(const Eigen::Quaterniond& q, const int order[3]) {
  // Eigen's eulerAngles(a0, a1, a2) returns angles for R = R_a0 * R_a1 * R_a2,
  // which is exactly the intrinsic order a BVH CHANNELS line lists.
  const Eigen::Vector3d radians = q.toRotationMatrix().eulerAngles(order[0], order[1], order[2]);
  Eigen::Vector3d degrees = radians * (180.0 / kPi);
  // eulerAngles puts the first angle in [0, pi]; prefer the equivalent set
  // with the smallest magnitudes, which is what animators expect to read.
  const bool tait_bryan = order[0] != order[2];
  if (tait_bryan) {
    const Eigen::Vector3d alt(degrees[0] - 180.0, 180.0 - degrees[1], degrees[2] - 180.0);
    auto wrap = [](double a) { return std::remainder(a, 360.0); };
    const Eigen::Vector3d a(wrap(degrees[0]), wrap(degrees[1]), wrap(degrees[2]));
    const Eigen::Vector3d b(wrap(alt[0]), wrap(alt[1]), wrap(alt[2]));
    degrees = b.cwiseAbs().sum() < a.cwiseAbs().sum() ? b : a;
  }
  return degrees;
}

Eigen::Quaterniond SwingBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double nf = from.norm();
  const double nt = to.norm();
  if (nf < 1e-12 || nt < 1e-12) return Eigen::Quaterniond::Identity();
  // FromTwoVectors handles the antiparallel case by picking a perpendicular axis.
  return Eigen::Quaterniond::FromTwoVectors(from / nf, to / nt).normalized();
}

Eigen::Quaterniond FitRotation(const std::vector<Eigen::Vector3d>& a,
                               const std::vector<Eigen::Vector3d>& b,
                               const std::vector<double>& weights) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) h += weights[i] * b[i] * a[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
  return Eigen::Quaterniond(r).normalized();
}

Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace poise
