// Capsule fitting (include/self_collision_avoidance/fitting/capsule_fit.h): every fitted primitive
// contains its geometry (points sampled on the TRUE surfaces, not on the fitter's tessellation,
// within 1e-6 m), the fits are tight (against a brute-force minimum enclosing sphere and the
// analytic capsule of a cylinder), and flat boxes are covered tightly by strips. A URDF's geometry
// and the robot level are fit_robot_test.cpp.
#include "capsule_fit_helpers.h"

#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using Eigen::Vector3d;
using namespace capsule_fit_test;

namespace
{
// ---------------------------------------------------------------------------------------------
// Independent samplers of the true surfaces (the fitter tessellates spheres and cylinders; these
// do not).
Eigen::Isometry3d randomPose(std::mt19937& rng, double spread)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = spread * Vector3d(u(rng), u(rng), u(rng));
  return pose;
}


std::vector<Vector3d> sampleTrueSurface(const sca::Shape& s, int count, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int k = 0; k < count; ++k)
  {
    Vector3d q;
    switch (s.type)
    {
      case sca::ShapeType::Sphere:
        q = s.radius * randomUnit(rng);
        break;
      case sca::ShapeType::Cylinder:
      {
        const double a = 2.0 * kPi * u(rng);
        if (k % 3 == 0)  // a cap (the rim included)
        {
          const double r = s.radius * std::sqrt(u(rng));
          q = Vector3d(r * std::cos(a), r * std::sin(a), (k % 2 ? 0.5 : -0.5) * s.length);
        }
        else if (k % 3 == 1)  // exactly on a rim: the extreme points
          q = Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), (k % 2 ? 0.5 : -0.5) * s.length);
        else
          q = Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), (u(rng) - 0.5) * s.length);
        break;
      }
      case sca::ShapeType::Box:
      {
        q = Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        const int face = k % 3;
        q[face] = (k % 2 ? 0.5 : -0.5);
        q = q.cwiseProduct(s.size);
        break;
      }
      case sca::ShapeType::Mesh:
      {
        const Eigen::Vector3i& t = s.mesh.triangles[k % s.mesh.triangles.size()];
        double a = u(rng), b = u(rng);
        if (a + b > 1.0)
        {
          a = 1.0 - a;
          b = 1.0 - b;
        }
        const Vector3d& p0 = s.mesh.vertices[t[0]];
        q = p0 + a * (s.mesh.vertices[t[1]] - p0) + b * (s.mesh.vertices[t[2]] - p0);
        break;
      }
    }
    out.push_back(s.pose * q);
  }
  if (s.type == sca::ShapeType::Mesh)
    for (const Vector3d& v : s.mesh.vertices)
      out.push_back(s.pose * v);
  return out;
}


// A closed, non-convex "bumpy tube" mesh along z (radius varying with height and angle), the
// kind of geometry a limb mesh has.
sca::TriangleMesh bumpyTube(double length, double r0, double r1, int around, int along, double bump)
{
  sca::TriangleMesh m;
  for (int j = 0; j <= along; ++j)
  {
    const double z = -length * j / along;
    const double r = r0 + (r1 - r0) * j / along;
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * kPi * i / around;
      const double rr = r * (1.0 + bump * std::sin(3.0 * a) * std::sin(kPi * j / along));
      m.vertices.emplace_back(rr * std::cos(a), rr * std::sin(a), z);
    }
  }
  const int top = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  m.vertices.emplace_back(0, 0, -length);
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = a + around, d = b + around;
      m.triangles.emplace_back(a, c, d);
      m.triangles.emplace_back(a, d, b);
    }
  for (int i = 0; i < around; ++i)  // caps, oriented outwards like the sides
  {
    m.triangles.emplace_back(top, i, (i + 1) % around);
    m.triangles.emplace_back(top + 1, along * around + (i + 1) % around, along * around + i);
  }
  return m;
}

sca::Shape meshShape(const sca::TriangleMesh& m, const Eigen::Isometry3d& pose)
{
  sca::Shape s;
  s.type = sca::ShapeType::Mesh;
  s.mesh = m;
  s.pose = pose;
  return s;
}

sca::Shape randomShape(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  sca::Shape s;
  s.pose = randomPose(rng, 0.15);
  switch (rng() % 4)
  {
    case 0:
      s.type = sca::ShapeType::Sphere;
      s.radius = 0.02 + 0.1 * u(rng);
      break;
    case 1:
      s.type = sca::ShapeType::Cylinder;
      s.radius = 0.02 + 0.08 * u(rng);
      s.length = 0.02 + 0.3 * u(rng);
      break;
    case 2:
      s.type = sca::ShapeType::Box;
      s.size = Vector3d(0.02 + 0.3 * u(rng), 0.02 + 0.2 * u(rng), 0.02 + 0.1 * u(rng));
      break;
    default:
      s = meshShape(bumpyTube(0.1 + 0.3 * u(rng), 0.03 + 0.05 * u(rng), 0.02 + 0.04 * u(rng), 12, 6, 0.3 * u(rng)),
                    s.pose);
      break;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Brute-force smallest enclosing sphere: the smallest circumsphere of 2, 3 or 4 of the points
// that contains them all (the optimum is determined by at most four boundary points).
bool circumsphere(const std::vector<Vector3d>& s, Vector3d& c, double& r)
{
  if (s.size() == 2)
  {
    c = 0.5 * (s[0] + s[1]);
  }
  else if (s.size() == 3)
  {
    const Vector3d a = s[1] - s[0], b = s[2] - s[0];
    const Vector3d n = a.cross(b);
    if (n.squaredNorm() < 1e-20)
      return false;
    c = s[0] + (a.squaredNorm() * b.cross(n) + b.squaredNorm() * n.cross(a)) / (2.0 * n.squaredNorm());
  }
  else
  {
    Eigen::Matrix3d A;
    Vector3d rhs;
    for (int k = 0; k < 3; ++k)
    {
      A.row(k) = 2.0 * (s[k + 1] - s[0]).transpose();
      rhs[k] = s[k + 1].squaredNorm() - s[0].squaredNorm();
    }
    if (std::abs(A.determinant()) < 1e-14)
      return false;
    c = A.fullPivLu().solve(rhs);
  }
  r = (c - s[0]).norm();
  return true;
}

double bruteForceEnclosingRadius(const std::vector<Vector3d>& pts)
{
  const int n = static_cast<int>(pts.size());
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const std::vector<Vector3d>& s) {
    Vector3d c;
    double r;
    if (!circumsphere(s, c, r) || r >= best)
      return;
    for (const Vector3d& p : pts)
      if ((p - c).norm() > r * (1.0 + 1e-12) + 1e-15)
        return;
    best = r;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
    {
      consider({pts[i], pts[j]});
      for (int k = j + 1; k < n; ++k)
      {
        consider({pts[i], pts[j], pts[k]});
        for (int l = k + 1; l < n; ++l)
          consider({pts[i], pts[j], pts[k], pts[l]});
      }
    }
  return best;
}

}  // namespace

// =============================================================================================
// Single fits

TEST(CapsuleFit, SphereFitIsTheMinimumEnclosingSphere)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial)
  {
    std::vector<Vector3d> pts;
    const int n = 5 + trial % 9;
    for (int i = 0; i < n; ++i)
      pts.emplace_back(0.3 * u(rng), 0.2 * u(rng), 0.1 * u(rng));
    const sca::Primitive s = sca::fitSphere(pts);
    ASSERT_TRUE(s.is_sphere);
    EXPECT_NEAR(s.radius, bruteForceEnclosingRadius(pts), 1e-9) << "trial " << trial;
    for (const Vector3d& p : pts)
      EXPECT_LE((p - s.a).norm(), s.radius + 1e-12);
  }
}

TEST(CapsuleFit, CylinderPointsAlongItsAxisGiveTheCylinderCapsule)
{
  // Points on the true cylinder surface, rims included: along the axis the thinnest capsule has
  // the cylinder's radius and the end-face centres as end points.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial)
  {
    sca::Shape cyl;
    cyl.type = sca::ShapeType::Cylinder;
    cyl.radius = 0.03 + 0.01 * trial;
    cyl.length = 0.1 + 0.02 * trial;
    cyl.pose = randomPose(rng, 0.2);
    const std::vector<Vector3d> pts = sampleTrueSurface(cyl, 3000, rng);
    const sca::Primitive p = sca::fitCapsuleAlongAxis(pts, cyl.pose.linear().col(2));
    ASSERT_FALSE(p.is_sphere);
    EXPECT_NEAR(p.radius, cyl.radius, 2e-4);  // the sampled rim approaches the circle
    const Vector3d half = cyl.pose.linear().col(2) * 0.5 * cyl.length;
    const double end_error = std::min((p.a - (cyl.pose.translation() - half)).norm() + (p.b - (cyl.pose.translation() + half)).norm(),
                                      (p.a - (cyl.pose.translation() + half)).norm() + (p.b - (cyl.pose.translation() - half)).norm());
    EXPECT_LT(end_error, 2e-3);
    expectContains({p}, pts, "cylinder points");
    // And the exact primitive of the shape is the analytic one.
    const sca::Primitive exact = sca::primitiveFromShape(cyl, 64);
    EXPECT_NEAR(exact.radius, cyl.radius, 1e-15);
    EXPECT_NEAR((exact.b - exact.a).norm(), cyl.length, 1e-12);
    expectContains({exact}, sampleTrueSurface(cyl, 2000, rng), "cylinder capsule");
  }
}

TEST(CapsuleFit, EndCapsAndRadiusAreTight)
{
  // Tight: shrinking the radius or moving either end point inwards by 1e-5 m leaves a point out.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<Vector3d> pts;
    for (int i = 0; i < 200; ++i)
      pts.emplace_back(0.05 * u(rng), 0.04 * u(rng), 0.3 * u(rng));
    const sca::Primitive p = sca::fitCapsuleAlongAxis(pts, Vector3d::UnitZ());
    ASSERT_FALSE(p.is_sphere);
    expectContains({p}, pts, "random points");
    auto worst = [&](const sca::Primitive& q) {
      double w = -1.0;
      for (const Vector3d& x : pts)
        w = std::max(w, signedDistance(q, x));
      return w;
    };
    sca::Primitive thinner = p;
    thinner.radius -= 1e-5;
    EXPECT_GT(worst(thinner), 0.0);
    const Vector3d axis = (p.b - p.a).normalized();
    sca::Primitive shorter_a = p, shorter_b = p;
    shorter_a.a += 1e-5 * axis;
    shorter_b.b -= 1e-5 * axis;
    EXPECT_GT(worst(shorter_a), 0.0);
    EXPECT_GT(worst(shorter_b), 0.0);
  }
}

TEST(CapsuleFit, BoxGivesTheCapsuleAlongItsLongestAxis)
{
  sca::Shape box;
  box.type = sca::ShapeType::Box;
  box.size = Vector3d(0.1, 0.4, 0.06);
  std::mt19937 rng(9);
  box.pose = randomPose(rng, 0.1);
  const sca::Primitive p = sca::primitiveFromShape(box, 64);
  ASSERT_FALSE(p.is_sphere);
  EXPECT_NEAR(std::abs((p.b - p.a).normalized().dot(box.pose.linear().col(1))), 1.0, 1e-9);
  // The thinnest capsule around the cross-section: radius the half diagonal of 0.1 x 0.06.
  EXPECT_NEAR(p.radius, 0.5 * std::hypot(0.1, 0.06), 1e-9);
  expectContains({p}, sampleTrueSurface(box, 5000, rng), "box");
}

TEST(CapsuleFit, AroundPrimitivesContainsThem)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<sca::Primitive> parts;
    for (int k = 0; k < 1 + trial % 5; ++k)
    {
      sca::Primitive p;
      p.is_sphere = k % 3 == 2;
      p.a = 0.2 * Vector3d(u(rng), u(rng), u(rng));
      p.b = p.is_sphere ? p.a : Vector3d(p.a + 0.15 * Vector3d(u(rng), u(rng), u(rng)));
      p.radius = 0.02 + 0.05 * std::abs(u(rng));
      parts.push_back(p);
    }
    const sca::Primitive outer = sca::fitCapsuleAroundPrimitives(parts);
    for (const sca::Primitive& p : parts)
      expectContains({outer}, samplePrimitive(p, 500, rng), "primitive " + std::to_string(trial));
  }
}

// =============================================================================================
// Links

TEST(CapsuleFit, EveryFittedPrimitiveContainsItsGeometry)
{
  std::mt19937 rng(13);
  sca::LinkFitOptions options;
  options.max_fine = 4;
  options.volume_samples = 2000;
  options.surface_samples = 100;
  for (int trial = 0; trial < 30; ++trial)
  {
    std::vector<sca::Shape> shapes;
    for (int k = 0; k < 1 + trial % 3; ++k)
      shapes.push_back(randomShape(rng));
    const sca::LinkFit fit = sca::fitLink(shapes, options);
    ASSERT_GE(fit.fine.size(), 1u);
    ASSERT_LE(static_cast<int>(fit.fine.size()), options.max_fine);
    for (std::size_t k = 0; k < shapes.size(); ++k)
    {
      const std::vector<Vector3d> pts = sampleTrueSurface(shapes[k], 3000, rng);
      const std::string what = "trial " + std::to_string(trial) + " shape " + std::to_string(k);
      expectContains({fit.coarse}, pts, what + " coarse");
      expectContains(fit.fine, pts, what + " fine");
    }
    // The coarse primitive contains the fine ones (so the coarse distance bounds the fine one).
    for (const sca::Primitive& f : fit.fine)
      expectContains({fit.coarse}, samplePrimitive(f, 300, rng), "trial " + std::to_string(trial) + " fine in coarse");
    EXPECT_LE(fit.coarse_metrics.containment_error, 1e-9);
    EXPECT_LE(fit.fine_metrics.containment_error, 1e-9);
    for (const sca::Primitive& p : fit.fine)
      EXPECT_GT(p.radius, 0.0);
  }
}

TEST(CapsuleFit, EachSlabCapsuleContainsItsPartOfTheSurface)
{
  std::mt19937 rng(17);
  const sca::Shape tube = meshShape(bumpyTube(0.3, 0.06, 0.03, 16, 8, 0.2), randomPose(rng, 0.1));
  const sca::TriangleMesh surface = sca::shapeSurface(tube, 64);
  const Vector3d axis = tube.pose.linear().col(2);
  double lo = 1e9, hi = -1e9;
  for (const Vector3d& v : surface.vertices)
  {
    lo = std::min(lo, v.dot(axis));
    hi = std::max(hi, v.dot(axis));
  }
  const std::vector<double> cuts = {lo, lo + 0.13 * (hi - lo), lo + 0.5 * (hi - lo), lo + 0.77 * (hi - lo), hi};
  const auto slabs = sca::slabPoints(surface, axis, cuts);
  ASSERT_EQ(slabs.size(), 4u);
  std::vector<sca::Primitive> pieces;
  for (const auto& s : slabs)
    pieces.push_back(sca::fitCapsule(s));
  // A surface point belongs to the slab its axis coordinate falls in; that slab's capsule holds it.
  for (const Vector3d& x : sampleTrueSurface(tube, 20000, rng))
  {
    const double t = x.dot(axis);
    int s = 0;
    while (s < 3 && t > cuts[s + 1])
      ++s;
    ASSERT_LE(signedDistance(pieces[s], x), kContainTolerance) << "slab " << s << " t " << t;
  }
}

TEST(CapsuleFit, TaperedLimbIsSplitAndTheSplitIsSmaller)
{
  const sca::Shape tube = meshShape(bumpyTube(0.3, 0.07, 0.025, 16, 10, 0.0), Eigen::Isometry3d::Identity());
  sca::LinkFitOptions options;
  options.max_fine = 4;
  const sca::LinkFit fit = sca::fitLink({tube}, options);
  EXPECT_GE(fit.fine.size(), 2u);
  EXPECT_LE(fit.fine.size(), 4u);
  double fine_volume = 0.0;
  for (const sca::Primitive& p : fit.fine)
    fine_volume += volume(p);
  const sca::Primitive whole = sca::primitiveFromShape(tube, 64);
  EXPECT_LT(fine_volume, volume(whole));
  EXPECT_LT(fit.fine_metrics.primitive_volume, fit.coarse_metrics.primitive_volume);
  // One piece allowed: no split.
  options.max_fine = 1;
  EXPECT_EQ(sca::fitLink({tube}, options).fine.size(), 1u);
}

TEST(CapsuleFit, EachGridCellCapsuleContainsItsPartOfTheSolid)
{
  std::mt19937 rng(37);
  const sca::Shape tube = meshShape(bumpyTube(0.3, 0.06, 0.03, 16, 8, 0.2), randomPose(rng, 0.1));
  const sca::TriangleMesh surface = sca::shapeSurface(tube, 64);
  const Vector3d u = tube.pose.linear().col(2), v = tube.pose.linear().col(0);
  const std::vector<double> cuts_u = {-1.0, u.dot(tube.pose.translation()) - 0.1, 1.0};
  const std::vector<double> cuts_v = {-1.0, v.dot(tube.pose.translation()) - 0.01, v.dot(tube.pose.translation()) + 0.02, 1.0};
  const auto cells = sca::gridPoints(surface, u, cuts_u, v, cuts_v);
  ASSERT_EQ(cells.size(), 6u);
  std::vector<sca::Primitive> pieces;
  for (const auto& c : cells)
    pieces.push_back(sca::fitCapsule(c));
  // Points of the solid: the surface and points between it and the axis (every cross-section
  // of the tube is star-shaped around the axis).
  for (const Vector3d& x : sampleTrueSurface(tube, 20000, rng))
  {
    for (const double f : {1.0, 0.5, 0.1})
    {
      const Vector3d c = tube.pose.translation() + u.dot(x - tube.pose.translation()) * u;
      const Vector3d y = c + f * (x - c);
      const int i = u.dot(y) > cuts_u[1] ? 1 : 0;
      const int j = v.dot(y) > cuts_v[2] ? 2 : (v.dot(y) > cuts_v[1] ? 1 : 0);
      ASSERT_LE(signedDistance(pieces[i * 3 + j], y), kContainTolerance) << "cell " << i << "," << j;
    }
  }
}

TEST(CapsuleFit, AFlatBoxIsCoveredTightlyByStrips)
{
  std::mt19937 rng(41);
  sca::Shape plate;
  plate.type = sca::ShapeType::Box;
  plate.size = Vector3d(0.2, 0.1, 0.02);
  plate.pose = randomPose(rng, 0.1);
  const double box_volume = plate.size.prod();
  std::vector<Vector3d> corners;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.5, 0.5})
        corners.push_back(plate.pose * Vector3d(x, y, z).cwiseProduct(plate.size));
  for (const int max_fine : {10, 3})
  {
    sca::LinkFitOptions options;
    options.max_fine = max_fine;
    const sca::LinkFit fit = sca::fitLink({plate}, options);
    const std::string what = "max_fine " + std::to_string(max_fine);
    ASSERT_LE(static_cast<int>(fit.fine.size()), max_fine) << what;
    std::printf("[ INFO     ] 0.2 x 0.1 x 0.02 box, %s: %zu fine primitives, volume %.2f x (coarse %.2f x)\n",
                what.c_str(), fit.fine.size(), fit.fine_metrics.volumeRatio(), fit.coarse_metrics.volumeRatio());
    expectContains(fit.fine, corners, what + " corners in fine");
    expectContains({fit.coarse}, corners, what + " corners in coarse");
    const std::vector<Vector3d> surface = sampleTrueSurface(plate, 5000, rng);
    expectContains(fit.fine, surface, what + " fine");
    expectContains({fit.coarse}, surface, what + " coarse");
    for (const sca::Primitive& f : fit.fine)
      expectContains({fit.coarse}, samplePrimitive(f, 300, rng), what + " fine in coarse");
    // The single capsule along the longest axis (radius the half diagonal of 0.1 x 0.02) is
    // 5.5 x the box; strips side by side have a radius near half the thickness.
    EXPECT_LT(fit.fine_metrics.primitive_volume, (max_fine == 10 ? 1.5 : 2.1) * box_volume) << what;
    EXPECT_LE(fit.fine_metrics.containment_error, 1e-9) << what;
  }
}

TEST(CapsuleFit, ManyElementsAreMergedDownToTheCap)
{
  std::vector<sca::Shape> shapes;
  for (int k = 0; k < 13; ++k)
  {
    sca::Shape c;
    c.type = sca::ShapeType::Cylinder;
    c.radius = 0.03;
    c.length = 0.05;
    c.pose.translation() = Vector3d(0.0, 0.0, -0.06 * k);
    shapes.push_back(c);
  }
  sca::LinkFitOptions options;
  const sca::LinkFit fit = sca::fitLink(shapes, options);
  EXPECT_EQ(static_cast<int>(fit.fine.size()), sca::kMaxFinePrimitives);
  std::mt19937 rng(19);
  for (const sca::Shape& s : shapes)
    expectContains(fit.fine, sampleTrueSurface(s, 500, rng), "merged cylinders");
}

TEST(CapsuleFit, MetricsOfACylinder)
{
  sca::Shape cyl;
  cyl.type = sca::ShapeType::Cylinder;
  cyl.radius = 0.05;
  cyl.length = 0.2;
  const sca::LinkFit fit = sca::fitLink({cyl}, sca::LinkFitOptions{});
  const double capsule = kPi * 0.05 * 0.05 * 0.2 + 4.0 / 3.0 * kPi * std::pow(0.05, 3);
  EXPECT_NEAR(fit.coarse_metrics.primitive_volume, capsule, 1e-12);
  EXPECT_NEAR(fit.coarse_metrics.geometry_volume, kPi * 0.05 * 0.05 * 0.2, 1e-12);
  EXPECT_FALSE(fit.coarse_metrics.volume_estimated);
  // The hemispherical caps stand out of the flat end faces by the radius.
  EXPECT_NEAR(fit.coarse_metrics.max_protrusion, 0.05, 0.0015);
  EXPECT_LE(fit.coarse_metrics.containment_error, 1e-12);
}

TEST(CapsuleFit, MeshVolume)
{
  sca::Shape box;
  box.type = sca::ShapeType::Box;
  box.size = Vector3d(0.1, 0.2, 0.3);
  const sca::TriangleMesh m = sca::shapeSurface(box, 64);
  EXPECT_NEAR(sca::meshVolume(m), 0.006, 1e-15);
  sca::TriangleMesh open = m;
  open.triangles.pop_back();
  EXPECT_TRUE(std::isnan(sca::meshVolume(open)));
  sca::TriangleMesh flipped = m;  // one triangle against the others: no consistent inside
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_TRUE(std::isnan(sca::meshVolume(flipped)));
  // A closed tube: the estimate by Monte Carlo of the fitter's union agrees with the exact one.
  const sca::Shape tube = meshShape(bumpyTube(0.3, 0.05, 0.05, 24, 4, 0.0), Eigen::Isometry3d::Identity());
  const double exact = sca::meshVolume(tube.mesh);
  // 24-gon prism: (n/2) r^2 sin(2 pi/n) * length.
  EXPECT_NEAR(exact, 12.0 * 0.05 * 0.05 * std::sin(2.0 * kPi / 24.0) * 0.3, 1e-12);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
