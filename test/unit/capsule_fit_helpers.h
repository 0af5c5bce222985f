// Helpers shared by the capsule fitting tests (capsule_fit_test.cpp, fit_robot_test.cpp,
// joint_groups_test.cpp): the containment tolerance, an own sampler of primitives and distance to
// them (written here independently of the fitter), the containment check and the segments of a
// URDF fitted with the default options.
#pragma once

#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/segment_distance.h>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace capsule_fit_test
{
namespace sca = self_collision_avoidance;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kContainTolerance = 1e-6;  // m: inside, within 1e-6 m

inline std::string sourcePath(const std::string& relative) { return std::string(SCA_SOURCE_DIR) + "/" + relative; }

inline Vector3d randomUnit(std::mt19937& rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Points on a primitive's surface (own sampler).
inline std::vector<Vector3d> samplePrimitive(const sca::Primitive& p, int count, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int k = 0; k < count; ++k)
  {
    const Vector3d c = p.is_sphere ? p.a : Vector3d(p.a + u(rng) * (p.b - p.a));
    out.push_back(c + p.radius * randomUnit(rng));  // inside or on the capsule
    if (!p.is_sphere && k % 2 == 0)
    {
      // On the cylindrical part's surface.
      const Vector3d axis = (p.b - p.a).normalized();
      Vector3d d = randomUnit(rng);
      d = (d - d.dot(axis) * axis).normalized();
      out.push_back(c + p.radius * d);
    }
  }
  return out;
}

// Distance of a point to a capsule, written here independently of the fitter.
inline double signedDistance(const sca::Primitive& p, const Vector3d& x)
{
  const sca::SegmentClosestPoints c = sca::closestPointsSegmentSegment(p.a, p.b, x, x);
  return c.distance - p.radius;
}

inline double unionDistance(const std::vector<sca::Primitive>& ps, const Vector3d& x)
{
  double d = std::numeric_limits<double>::infinity();
  for (const sca::Primitive& p : ps)
    d = std::min(d, signedDistance(p, x));
  return d;
}

inline double volume(const sca::Primitive& p)
{
  const double l = p.is_sphere ? 0.0 : (p.b - p.a).norm();
  return kPi * p.radius * p.radius * l + 4.0 / 3.0 * kPi * std::pow(p.radius, 3);
}

inline void expectContains(const std::vector<sca::Primitive>& primitives, const std::vector<Vector3d>& points,
                           const std::string& what)
{
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vector3d& x : points)
    worst = std::max(worst, unionDistance(primitives, x));
  EXPECT_LE(worst, kContainTolerance) << what << ": a point is " << worst << " m outside";
}

// A segment per link with geometry, fitted with the default options.
inline std::vector<sca::Segment> fittedSegments(const std::string& urdf_text, const sca::KinematicModel& model,
                                                const sca::MeshLoader& loader)
{
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_text);
  std::vector<sca::Segment> segments;
  for (const sca::LinkGeometry& g : sca::collectGeometry(*urdf, model.linkNames(), loader))
  {
    if (g.shapes.empty())
      continue;
    const sca::LinkFit fit = sca::fitLink(g.shapes, sca::LinkFitOptions{});
    sca::Segment s;
    s.link = g.link;
    s.coarse = fit.coarse;
    s.fine = fit.fine;
    segments.push_back(s);
  }
  return segments;
}

}  // namespace capsule_fit_test
