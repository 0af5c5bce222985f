// Primitives: construction, volume, signed distance, surface samples (see capsule_fit.h).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace self_collision_avoidance
{
namespace fitting_detail
{
void orthonormalBasis(const Vec3& axis, Vec3& e1, Vec3& e2)
{
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = axis.cross(helper).normalized();
  e2 = axis.cross(e1);
}

Primitive makeSphere(const Vec3& center, double radius)
{
  Primitive p;
  p.is_sphere = true;
  p.a = p.b = center;
  p.radius = std::max(radius, kMinRadius);
  return p;
}

Primitive makeCapsule(const Vec3& a, const Vec3& b, double radius)
{
  if ((b - a).norm() < kZeroLength)
    return makeSphere(0.5 * (a + b), radius);
  Primitive p;
  p.is_sphere = false;
  p.a = a;
  p.b = b;
  p.radius = std::max(radius, kMinRadius);
  return p;
}

Primitive oriented(Primitive p)
{
  if (!p.is_sphere && p.b.norm() < p.a.norm())
    std::swap(p.a, p.b);
  return p;
}

double capsuleVolume(double r, double length) { return kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r; }

Vec3 primitiveAxis(const Primitive& p) { return p.is_sphere ? Vec3::Zero() : Vec3(p.b - p.a); }

void growBounds(const Primitive& p, Vec3& lo, Vec3& hi)
{
  lo = lo.cwiseMin(p.a.cwiseMin(p.b) - Vec3::Constant(p.radius));
  hi = hi.cwiseMax(p.a.cwiseMax(p.b) + Vec3::Constant(p.radius));
}

Vec3 randomInBox(const Vec3& lo, const Vec3& hi, std::uniform_real_distribution<double>& unit, std::mt19937& rng)
{
  return lo + (hi - lo).cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
}

Points samplePrimitiveSurface(const Primitive& p, int count)
{
  Points out;
  const Vec3 axis = p.is_sphere ? Vec3::UnitZ() : Vec3((p.b - p.a).normalized());
  Vec3 e1, e2;
  orthonormalBasis(axis, e1, e2);
  const double length = p.is_sphere ? 0.0 : (p.b - p.a).norm();
  const double cap_area = 4.0 * kPi * p.radius * p.radius;
  const double side_area = 2.0 * kPi * p.radius * length;
  const int cap_count = std::max(20, static_cast<int>(count * cap_area / (cap_area + side_area)));
  const int side_count = std::max(0, count - cap_count);
  // Fibonacci spiral on the full sphere: the lower half goes to end a, the upper to end b.
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < cap_count; ++k)
  {
    const double z = 1.0 - 2.0 * (k + 0.5) / cap_count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 d = r * std::cos(golden * k) * e1 + r * std::sin(golden * k) * e2 + z * axis;
    out.push_back((z >= 0.0 ? p.b : p.a) + p.radius * d);
  }
  if (side_count > 0 && length > 0.0)
  {
    const int around = std::max(8, static_cast<int>(std::sqrt(side_count * 2.0 * kPi * p.radius / length)));
    const int along = std::max(2, side_count / around);
    for (int j = 0; j < along; ++j)
    {
      const Vec3 c = p.a + (p.b - p.a) * (j + 0.5) / along;
      for (int i = 0; i < around; ++i)
      {
        const double a = 2.0 * kPi * (i + 0.5 * (j % 2)) / around;
        out.push_back(c + p.radius * (std::cos(a) * e1 + std::sin(a) * e2));
      }
    }
  }
  return out;
}
}  // namespace fitting_detail

using namespace fitting_detail;

double primitiveVolume(const Primitive& p) { return capsuleVolume(p.radius, p.is_sphere ? 0.0 : (p.b - p.a).norm()); }

double primitiveSignedDistance(const Primitive& p, const Eigen::Vector3d& point)
{
  if (p.is_sphere)
    return (point - p.a).norm() - p.radius;
  const Vec3 ab = p.b - p.a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::min(1.0, std::max(0.0, (point - p.a).dot(ab) / len2)) : 0.0;
  return (point - (p.a + s * ab)).norm() - p.radius;
}

double unionSignedDistance(const std::vector<Primitive>& primitives, const Eigen::Vector3d& point)
{
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& p : primitives)
    best = std::min(best, primitiveSignedDistance(p, point));
  return best;
}

}  // namespace self_collision_avoidance
