// Geometry elements of a link (sphere, box, cylinder, mesh): surface, hull points, volume,
// distance and inside test (see capsule_fit.h).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace self_collision_avoidance
{
namespace fitting_detail
{
bool insideShape(const Shape& s, const Vec3& p)
{
  const Vec3 q = s.pose.inverse() * p;
  switch (s.type)
  {
    case ShapeType::Sphere:
      return q.norm() <= s.radius;
    case ShapeType::Box:
      return (q.cwiseAbs() - 0.5 * s.size).maxCoeff() <= 0.0;
    case ShapeType::Cylinder:
      return std::hypot(q.x(), q.y()) <= s.radius && std::abs(q.z()) <= 0.5 * s.length;
    case ShapeType::Mesh:
      return insideMesh(s.mesh, q);
  }
  return false;
}
}  // namespace fitting_detail

using namespace fitting_detail;

TriangleMesh shapeSurface(const Shape& shape, int resolution)
{
  const int n = std::max(8, resolution);
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return transformed(sphereMesh(shape.radius, n, 1.0), shape.pose);
    case ShapeType::Box:
      return transformed(boxMesh(shape.size), shape.pose);
    case ShapeType::Cylinder:
      return transformed(cylinderMesh(shape.radius, shape.length, n, 1.0), shape.pose);
    case ShapeType::Mesh:
      return transformed(shape.mesh, shape.pose);
  }
  return {};
}

std::vector<Eigen::Vector3d> shapeHullPoints(const Shape& shape, int resolution)
{
  const int n = std::max(8, resolution);
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return transformed(sphereMesh(shape.radius, n, sphereHullScale(n)), shape.pose).vertices;
    case ShapeType::Cylinder:
      // The regular n-gon with vertices at r / cos(pi / n) has its edges tangent to the circle.
      return transformed(cylinderMesh(shape.radius, shape.length, n, 1.0 / std::cos(kPi / n)), shape.pose).vertices;
    case ShapeType::Box:
    case ShapeType::Mesh:
      return shapeSurface(shape, n).vertices;
  }
  return {};
}

double shapeVolume(const Shape& shape)
{
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return 4.0 / 3.0 * kPi * std::pow(shape.radius, 3);
    case ShapeType::Box:
      return shape.size.prod();
    case ShapeType::Cylinder:
      return kPi * shape.radius * shape.radius * shape.length;
    case ShapeType::Mesh:
      return meshVolume(shape.mesh);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double shapeDistance(const Shape& shape, const Eigen::Vector3d& point)
{
  const Vec3 q = shape.pose.inverse() * point;
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return std::max(0.0, q.norm() - shape.radius);
    case ShapeType::Box:
      return (q.cwiseAbs() - 0.5 * shape.size).cwiseMax(0.0).norm();
    case ShapeType::Cylinder:
      return std::hypot(std::max(0.0, std::hypot(q.x(), q.y()) - shape.radius),
                        std::max(0.0, std::abs(q.z()) - 0.5 * shape.length));
    case ShapeType::Mesh:
    {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& t : shape.mesh.triangles)
      {
        const Vec3 c =
            closestPointOnTriangle(q, shape.mesh.vertices[t[0]], shape.mesh.vertices[t[1]], shape.mesh.vertices[t[2]]);
        best = std::min(best, (c - q).norm());
      }
      return best;
    }
  }
  return 0.0;
}

}  // namespace self_collision_avoidance
