// Capsule fitting (include/self_collision_avoidance/fitting/capsule_fit.h): every fitted primitive
// contains its geometry (points sampled on the TRUE surfaces, not on the fitter's tessellation,
// within 1e-6 m), the fits are tight (against a brute-force minimum enclosing sphere and the
// analytic capsule of a cylinder), bad geometry gets one message per element, and the
// robot-level part (rigid pairs, contact sampling, rest posture, effectors) does what the
// header says. The fitted model of urdf/humanoid.urdf is compared with the hand-written
// config/humanoid.yaml and the differences are printed.
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using Eigen::Vector3d;

namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kContainTolerance = 1e-6;  // m: inside, within 1e-6 m

std::string sourcePath(const std::string& relative) { return std::string(SCA_SOURCE_DIR) + "/" + relative; }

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

Vector3d randomUnit(std::mt19937& rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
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

// Points on a primitive's surface (own sampler).
std::vector<Vector3d> samplePrimitive(const sca::Primitive& p, int count, std::mt19937& rng)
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
double signedDistance(const sca::Primitive& p, const Vector3d& x)
{
  const sca::SegmentClosestPoints c = sca::closestPointsSegmentSegment(p.a, p.b, x, x);
  return c.distance - p.radius;
}

double unionDistance(const std::vector<sca::Primitive>& ps, const Vector3d& x)
{
  double d = std::numeric_limits<double>::infinity();
  for (const sca::Primitive& p : ps)
    d = std::min(d, signedDistance(p, x));
  return d;
}

double volume(const sca::Primitive& p)
{
  const double l = p.is_sphere ? 0.0 : (p.b - p.a).norm();
  return kPi * p.radius * p.radius * l + 4.0 / 3.0 * kPi * std::pow(p.radius, 3);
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

void expectContains(const std::vector<sca::Primitive>& primitives, const std::vector<Vector3d>& points,
                    const std::string& what)
{
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vector3d& x : points)
    worst = std::max(worst, unionDistance(primitives, x));
  EXPECT_LE(worst, kContainTolerance) << what << ": a point is " << worst << " m outside";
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

// =============================================================================================
// URDF geometry

namespace
{
const char* kBadGeometryUrdf = R"(<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><collision><geometry><box size="0.2 0.1 0.3"/></geometry></collision></link>
  <link name="good_mesh"><collision><geometry><mesh filename="package://x/good.stl" scale="2 2 2"/></geometry></collision></link>
  <link name="missing_mesh"><collision><geometry><mesh filename="package://x/missing.stl"/></geometry></collision></link>
  <link name="unsupported"><collision><geometry><mesh filename="file:///tmp/part.ply"/></geometry></collision></link>
  <link name="partly_bad">
    <collision><geometry><mesh filename="package://x/missing.stl"/></geometry></collision>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="no_geometry"/>
  <link name="visual_only"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <joint name="j1" type="fixed"><parent link="base"/><child link="good_mesh"/></joint>
  <joint name="j2" type="fixed"><parent link="base"/><child link="missing_mesh"/></joint>
  <joint name="j3" type="fixed"><parent link="base"/><child link="unsupported"/></joint>
  <joint name="j4" type="fixed"><parent link="base"/><child link="partly_bad"/></joint>
  <joint name="j5" type="fixed"><parent link="base"/><child link="no_geometry"/></joint>
  <joint name="j6" type="fixed"><parent link="base"/><child link="visual_only"/></joint>
</robot>)";

sca::TriangleMesh fakeLoader(const std::string& filename)
{
  if (filename == "package://x/good.stl")
  {
    sca::Shape box;
    box.type = sca::ShapeType::Box;
    box.size = Vector3d(0.05, 0.05, 0.1);
    return sca::shapeSurface(box, 8);
  }
  if (filename.size() > 4 && filename.substr(filename.size() - 4) == ".ply")
    throw std::runtime_error("unsupported mesh format '.ply'");
  throw std::runtime_error("cannot open the file");
}
}  // namespace

TEST(CapsuleFit, BadGeometryGetsOneMessagePerElementAndTheRestIsRead)
{
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(kBadGeometryUrdf);
  ASSERT_TRUE(urdf);
  const std::vector<std::string> names = {"base",    "good_mesh",   "missing_mesh", "unsupported",
                                          "partly_bad", "no_geometry", "visual_only"};
  const std::vector<sca::LinkGeometry> g = sca::collectGeometry(*urdf, names, fakeLoader);
  ASSERT_EQ(g.size(), names.size());
  auto find = [&](const std::string& name) -> const sca::LinkGeometry& {
    for (const sca::LinkGeometry& l : g)
      if (l.link == name)
        return l;
    throw std::runtime_error("no " + name);
  };
  EXPECT_EQ(find("base").shapes.size(), 1u);
  EXPECT_TRUE(find("base").errors.empty());
  ASSERT_EQ(find("good_mesh").shapes.size(), 1u);
  // The URDF scale is applied: the 0.1 m mesh is 0.2 m long.
  double zmin = 1e9, zmax = -1e9;
  for (const Vector3d& v : find("good_mesh").shapes[0].mesh.vertices)
  {
    zmin = std::min(zmin, v.z());
    zmax = std::max(zmax, v.z());
  }
  EXPECT_NEAR(zmax - zmin, 0.2, 1e-12);
  ASSERT_EQ(find("missing_mesh").errors.size(), 1u);
  EXPECT_NE(find("missing_mesh").errors[0].find("package://x/missing.stl"), std::string::npos);
  EXPECT_NE(find("missing_mesh").errors[0].find("cannot open"), std::string::npos);
  EXPECT_TRUE(find("missing_mesh").shapes.empty());
  ASSERT_EQ(find("unsupported").errors.size(), 1u);
  EXPECT_NE(find("unsupported").errors[0].find("unsupported"), std::string::npos);
  // One bad element of two: the other is still read.
  EXPECT_EQ(find("partly_bad").errors.size(), 1u);
  EXPECT_EQ(find("partly_bad").shapes.size(), 1u);
  EXPECT_TRUE(find("no_geometry").shapes.empty());
  EXPECT_TRUE(find("no_geometry").errors.empty());
  // The URDF has collision geometry: a visual-only link is one not meant to collide...
  EXPECT_TRUE(find("visual_only").shapes.empty());
  EXPECT_TRUE(find("visual_only").ignored_visual);
  // ...unless the per-link fallback is asked for.
  const std::vector<sca::LinkGeometry> fallback = sca::collectGeometry(*urdf, {"visual_only"}, fakeLoader, true);
  ASSERT_EQ(fallback.size(), 1u);
  EXPECT_TRUE(fallback[0].from_visual);
  EXPECT_EQ(fallback[0].shapes.size(), 1u);
  // A URDF without any collision geometry is fitted from its visuals.
  const urdf::ModelInterfaceSharedPtr visual_robot = urdf::parseURDF(R"(<robot name="v">
    <link name="a"><visual><geometry><sphere radius="0.05"/></geometry></visual></link></robot>)");
  ASSERT_TRUE(visual_robot);
  const std::vector<sca::LinkGeometry> v = sca::collectGeometry(*visual_robot, {"a"}, fakeLoader);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(v[0].from_visual);
  EXPECT_EQ(v[0].shapes.size(), 1u);
}

// =============================================================================================
// Robot level

namespace
{
// A torso with a shoulder, a 2-link arm and a rigidly attached leg:
// - upper_arm starts at the shoulder joint, which is inside the torso's surface: always in
//   contact with the torso, not adjacent to it (the shoulder link has a segment);
// - the leg hangs on a fixed joint beside the torso, the foot on another below it: torso-foot is
//   rigid (no joint between them moves) and not adjacent (the leg has a segment);
// - the forearm reaches the torso only in some postures; the elbow's mid-range puts it inside.
const char* kArmUrdf = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="torso"><collision><geometry><cylinder radius="0.1" length="0.4"/></geometry></collision></link>
  <link name="shoulder"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
  <link name="upper_arm"><collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.035" length="0.2"/></geometry></collision></link>
  <link name="forearm"><collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <link name="hand"/>
  <link name="leg"><collision><origin xyz="0 0 -0.2"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision></link>
  <joint name="shoulder_pitch" type="revolute"><parent link="torso"/><child link="shoulder"/>
    <origin xyz="0 0.12 0.15"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="shoulder_roll" type="revolute"><parent link="shoulder"/><child link="upper_arm"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.6" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 -0.2"/><axis xyz="1 0 0"/><limit lower="-2.6" upper="0" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="fixed"><parent link="forearm"/><child link="hand"/><origin xyz="0 0 -0.2"/></joint>
  <link name="foot"><collision><origin xyz="0.05 0 -0.03"/><geometry><box size="0.2 0.08 0.06"/></geometry></collision></link>
  <joint name="hip" type="fixed"><parent link="torso"/><child link="leg"/><origin xyz="0 -0.18 -0.2"/></joint>
  <joint name="ankle" type="fixed"><parent link="leg"/><child link="foot"/><origin xyz="0 0 -0.4"/></joint>
</robot>)";

struct ArmFixture
{
  sca::KinematicModel model = sca::KinematicModel::fromUrdfString(kArmUrdf);
  sca::CapsuleModel capsules;
  sca::Zones zones{0.1, 0.05, 0.003};

  ArmFixture()
  {
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(kArmUrdf);
    std::vector<sca::Segment> segments;
    for (const sca::LinkGeometry& g : sca::collectGeometry(*urdf, model.linkNames(), fakeLoader))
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
    capsules = sca::makeCapsuleModel(model, segments);
  }
  int pairIndex(const std::string& a, const std::string& b) const
  {
    for (std::size_t i = 0; i < capsules.pairs.size(); ++i)
    {
      const std::string& la = capsules.segments[capsules.pairs[i].a].link;
      const std::string& lb = capsules.segments[capsules.pairs[i].b].link;
      if ((la == a && lb == b) || (la == b && lb == a))
        return static_cast<int>(i);
    }
    return -1;
  }
};
}  // namespace

TEST(CapsuleFit, RigidPairsAreThoseNoJointMoves)
{
  ArmFixture f;
  const std::vector<sca::SegmentPair> rigid = sca::rigidPairs(f.model, f.capsules);
  std::set<std::string> names;
  for (const sca::SegmentPair& p : rigid)
    names.insert(f.capsules.segments[p.a].link + "-" + f.capsules.segments[p.b].link);
  EXPECT_EQ(names, std::set<std::string>({"torso-foot"}));
  EXPECT_LT(f.pairIndex("torso", "leg"), 0);  // adjacent: not a checked pair at all
  EXPECT_GE(f.pairIndex("shoulder", "leg"), 0);
}

TEST(CapsuleFit, ContactSamplingFindsThePairThatIsAlwaysInContactAndOnlyThat)
{
  ArmFixture f;
  const int samples = 500;
  const sca::ContactSampling s = sca::sampleContacts(f.model, f.capsules, f.zones, samples, 42);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.samples, samples);
  const int torso_upper = f.pairIndex("torso", "upper_arm");
  const int torso_forearm = f.pairIndex("torso", "forearm");
  ASSERT_GE(torso_upper, 0);
  ASSERT_GE(torso_forearm, 0);
  EXPECT_EQ(s.contact_count[torso_upper], samples);
  EXPECT_GT(s.contact_count[torso_forearm], 0);
  EXPECT_LT(s.contact_count[torso_forearm], samples);
  // No other pair is always in contact.
  for (std::size_t i = 0; i < f.capsules.pairs.size(); ++i)
  {
    if (static_cast<int>(i) == torso_upper)
      continue;
    EXPECT_LT(s.contact_count[i], samples) << f.capsules.segments[f.capsules.pairs[i].a].link << "-"
                                           << f.capsules.segments[f.capsules.pairs[i].b].link;
  }
}

TEST(CapsuleFit, RestPostureIsInsideTheLimitsAndClearOfTheYellowZone)
{
  ArmFixture f;
  // Exclude the always-in-contact pair (as the tool does), then find the rest posture.
  sca::CapsuleModel capsules = f.capsules;
  const int torso_upper = f.pairIndex("torso", "upper_arm");
  capsules.excluded.push_back(capsules.pairs[torso_upper]);
  capsules.pairs.erase(capsules.pairs.begin() + torso_upper);
  sca::RestPostureOptions options;
  const sca::RestPostureResult rest = sca::findRestPosture(f.model, capsules, f.zones, options);
  ASSERT_TRUE(rest.clear) << rest.method << " min " << rest.min_distance << " " << rest.closest_pair;
  for (int i = 0; i < f.model.dofCount(); ++i)
  {
    EXPECT_GE(rest.q[i], f.model.dofs()[i].lower);
    EXPECT_LE(rest.q[i], f.model.dofs()[i].upper);
  }
  // The mid-range elbow (-1.3) folds the forearm into the torso: the posture had to be moved.
  sca::KinematicState state = f.model.makeState();
  Eigen::VectorXd mid(f.model.dofCount());
  for (int i = 0; i < f.model.dofCount(); ++i)
    mid[i] = 0.5 * (f.model.dofs()[i].lower + f.model.dofs()[i].upper);
  // Independent check of the result: closed-form fine x fine distances over every checked pair.
  auto minDistance = [&](const Eigen::VectorXd& q) {
    f.model.forwardKinematics(q, state);
    double best = std::numeric_limits<double>::infinity();
    for (const sca::SegmentPair& p : capsules.pairs)
    {
      const sca::Segment& a = capsules.segments[p.a];
      const sca::Segment& b = capsules.segments[p.b];
      for (const sca::Primitive& pa : a.fine)
        for (const sca::Primitive& pb : b.fine)
        {
          const Eigen::Isometry3d& ta = state.link_poses[a.link_index];
          const Eigen::Isometry3d& tb = state.link_poses[b.link_index];
          best = std::min(best, sca::sweptLineDistance(ta * pa.a, ta * pa.b, pa.radius, tb * pb.a, tb * pb.b, pb.radius).distance);
        }
    }
    return best;
  };
  EXPECT_LT(minDistance(mid), f.zones.yellow_zone + options.margin);
  EXPECT_GE(minDistance(rest.q), f.zones.yellow_zone + options.margin);
  EXPECT_NEAR(minDistance(rest.q), rest.min_distance, 1e-9);
  std::printf("[ INFO     ] arm rest posture: %s, min distance %.4f m (%s)\n", rest.method.c_str(), rest.min_distance,
              rest.closest_pair.c_str());
}

// =============================================================================================
// The shipped humanoid: fitted against hand-written

namespace
{
std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool samePrimitive(const sca::Primitive& x, const sca::Primitive& y, double tol)
{
  if (x.is_sphere != y.is_sphere || std::abs(x.radius - y.radius) > tol)
    return false;
  return ((x.a - y.a).norm() < tol && (x.b - y.b).norm() < tol) || ((x.a - y.b).norm() < tol && (x.b - y.a).norm() < tol);
}

std::string describe(const sca::Primitive& p)
{
  char buf[200];
  if (p.is_sphere)
    std::snprintf(buf, sizeof buf, "sphere c [%.3f %.3f %.3f] r %.3f", p.a.x(), p.a.y(), p.a.z(), p.radius);
  else
    std::snprintf(buf, sizeof buf, "capsule [%.3f %.3f %.3f]-[%.3f %.3f %.3f] r %.3f", p.a.x(), p.a.y(), p.a.z(), p.b.x(),
                  p.b.y(), p.b.z(), p.radius);
  return buf;
}
}  // namespace

TEST(CapsuleFit, HumanoidFittedModelIsCloseToTheHandWrittenOne)
{
  const std::string urdf_text = readFile(sourcePath("urdf/humanoid.urdf"));
  ASSERT_FALSE(urdf_text.empty());
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf_text);
  const sca::RobotConfig hand = sca::parseRobotConfig(sca::loadYamlFile(sourcePath("config/humanoid.yaml")), model);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_text);
  ASSERT_TRUE(urdf);
  const std::vector<int> trunk = sca::trunkChain(model);
  std::vector<sca::Segment> fitted;
  for (const sca::LinkGeometry& g : sca::collectGeometry(*urdf, model.linkNames(), fakeLoader))
  {
    EXPECT_TRUE(g.errors.empty()) << g.link;
    if (g.shapes.empty())
      continue;
    sca::LinkFitOptions options;
    const bool is_trunk = std::find(trunk.begin(), trunk.end(), model.linkIndex(g.link)) != trunk.end();
    options.max_fine = is_trunk ? 10 : 3;
    const sca::LinkFit fit = sca::fitLink(g.shapes, options);
    sca::Segment s;
    s.link = g.link;
    s.link_index = model.linkIndex(g.link);
    s.coarse = fit.coarse;
    s.fine = fit.fine;
    fitted.push_back(s);
  }
  // Same segments.
  ASSERT_EQ(fitted.size(), hand.capsules.segments.size());
  std::mt19937 rng(23);
  for (const sca::Segment& h : hand.capsules.segments)
  {
    const auto it = std::find_if(fitted.begin(), fitted.end(), [&](const sca::Segment& s) { return s.link == h.link; });
    ASSERT_NE(it, fitted.end()) << h.link;
    // The URDF's collision cylinders mirror the hand-written fine capsules one to one (the
    // model's convention): the fitted fine model is the hand-written one.
    ASSERT_EQ(it->fine.size(), h.fine.size()) << h.link;
    for (const sca::Primitive& hf : h.fine)
    {
      const bool found = std::any_of(it->fine.begin(), it->fine.end(), [&](const sca::Primitive& f) { return samePrimitive(f, hf, 1e-9); });
      EXPECT_TRUE(found) << h.link << ": hand-written fine " << describe(hf) << " not fitted";
      // And the fitted coarse contains every hand-written fine primitive.
      expectContains({it->coarse}, samplePrimitive(hf, 400, rng), h.link + " coarse around the fine model");
    }
    const double vf = volume(it->coarse), vh = volume(h.coarse);
    std::printf("[ INFO     ] %-12s coarse fitted %s (%.2f dm^3) | hand-written %s (%.2f dm^3) | ratio %.2f\n",
                h.link.c_str(), describe(it->coarse).c_str(), vf * 1e3, describe(h.coarse).c_str(), vh * 1e3, vf / vh);
    // Close: the fitted coarse primitive is no larger than the hand-written one.
    EXPECT_LE(vf, vh * (1.0 + 1e-9)) << h.link;
  }
  // Exclusions: the hand-written rigid ones are exactly the fitter's rigid pairs.
  const sca::CapsuleModel all = sca::makeCapsuleModel(model, fitted);
  std::set<std::pair<std::string, std::string>> rigid, hand_excluded;
  auto key = [](std::string a, std::string b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); };
  for (const sca::SegmentPair& p : sca::rigidPairs(model, all))
    rigid.insert(key(all.segments[p.a].link, all.segments[p.b].link));
  for (const sca::SegmentPair& p : hand.capsules.excluded)
    hand_excluded.insert(key(hand.capsules.segments[p.a].link, hand.capsules.segments[p.b].link));
  for (const auto& r : rigid)
    EXPECT_TRUE(hand_excluded.count(r)) << "rigid pair " << r.first << "-" << r.second << " is checked by hand";
  int hand_only = 0;
  for (const auto& h : hand_excluded)
    if (!rigid.count(h))
    {
      // Adjacent pairs are excluded in both; everything else the hand-written config drops is a
      // pair its author found never close, which the fitter keeps (a pair is never excluded
      // merely because sampling never saw it close).
      const int a = all.segmentIndex(h.first), b = all.segmentIndex(h.second);
      const bool adjacent = std::any_of(all.excluded.begin(), all.excluded.end(), [&](const sca::SegmentPair& p) {
        return (p.a == a && p.b == b) || (p.a == b && p.b == a);
      });
      if (!adjacent)
        ++hand_only;
    }
  std::printf("[ INFO     ] exclusions: %zu rigid (fitted, all in the hand-written list), %d more in the "
              "hand-written list (never close, kept by the fitter)\n",
              rigid.size(), hand_only);
  // Effectors.
  const std::vector<sca::Effector> effectors = sca::findArmEffectors(model, hand.rest_posture);
  ASSERT_EQ(effectors.size(), hand.effectors.size());
  for (std::size_t i = 0; i < effectors.size(); ++i)
  {
    EXPECT_EQ(effectors[i].name, hand.effectors[i].name);
    EXPECT_EQ(effectors[i].frame, hand.effectors[i].frame);
  }
  EXPECT_EQ(model.linkName(sca::findTrunkLink(model)), "torso");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
