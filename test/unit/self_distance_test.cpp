// Self distance (paper Section II): FCL capsules/spheres, coarse/fine layers, zones.
//
// Oracles written here, independent of the code under test:
// - closestPtSegmentSegment(): Ericson, Real-Time Collision Detection (2005), Section 5.1.9;
// - brute force: every checked pair on the fine models, fine x fine, with that closed form.
#include "allocation_counter.h"
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>
#include <self_collision_avoidance/segment_zones.h>
#include <self_collision_avoidance/self_distance.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_sphere.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <new>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>


using namespace self_collision_avoidance;
using Eigen::Vector3d;

namespace
{
const std::string kSource = SCA_SOURCE_DIR;
const std::string kTestUrdf = kSource + "/test/data/self_distance_robot.urdf";
const std::string kTestYaml = kSource + "/test/data/self_distance_robot.yaml";
const std::string kHumanoidUrdf = kSource + "/urdf/humanoid.urdf";
const std::string kHumanoidYaml = kSource + "/config/humanoid.yaml";

// Agreement required between the implementation and the oracles (m): 1e-9.
constexpr double kTol = 1e-9;

// ---------------------------------------------------------------------------------------------
// Oracle: Ericson 2005, Section 5.1.9 "Closest points of two line segments". Computes
// c1 = p1 + s (q1 - p1), c2 = p2 + t (q2 - p2) minimising |c1 - c2|; returns |c1 - c2|^2.
double clampUnit(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

double closestPtSegmentSegment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2,
                               double& s, double& t, Vector3d& c1, Vector3d& c2)
{
  const double kEpsilon = 1e-18;  // squared length (m^2) below which a segment is a point
  const Vector3d d1 = q1 - p1;
  const Vector3d d2 = q2 - p2;
  const Vector3d r = p1 - p2;
  const double a = d1.dot(d1);
  const double e = d2.dot(d2);
  const double f = d2.dot(r);
  if (a <= kEpsilon && e <= kEpsilon)
  {
    s = t = 0.0;
  }
  else if (a <= kEpsilon)
  {
    s = 0.0;
    t = clampUnit(f / e);
  }
  else
  {
    const double c = d1.dot(r);
    if (e <= kEpsilon)
    {
      t = 0.0;
      s = clampUnit(-c / a);
    }
    else
    {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom != 0.0 ? clampUnit((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0)
      {
        t = 0.0;
        s = clampUnit(-c / a);
      }
      else if (t > 1.0)
      {
        t = 1.0;
        s = clampUnit((b - c) / a);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
  return (c1 - c2).squaredNorm();
}

// A primitive in the root frame.
struct WorldPrimitive
{
  Vector3d a, b;
  double radius;
};

WorldPrimitive toWorld(const Primitive& p, const Eigen::Isometry3d& pose)
{
  return { pose * p.a, pose * (p.is_sphere ? p.a : p.b), p.radius };
}

// Signed distance of two sphere-swept lines by the oracle.
double oracleDistance(const WorldPrimitive& x, const WorldPrimitive& y, Vector3d* core_x = nullptr,
                      Vector3d* core_y = nullptr)
{
  double s, t;
  Vector3d c1, c2;
  const double sq = closestPtSegmentSegment(x.a, x.b, y.a, y.b, s, t, c1, c2);
  if (core_x)
    *core_x = c1;
  if (core_y)
    *core_y = c2;
  return std::sqrt(sq) - x.radius - y.radius;
}

// Distance of a point to a segment (for "is this point on the primitive's surface").
double pointSegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b)
{
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? clampUnit((p - a).dot(ab) / len2) : 0.0;
  return (p - (a + t * ab)).norm();
}

Vector3d randomPoint(std::mt19937& rng, double half_width)
{
  std::uniform_real_distribution<double> u(-half_width, half_width);
  return Vector3d(u(rng), u(rng), u(rng));
}

Eigen::Isometry3d randomPose(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = randomPoint(rng, 1.0);
  return pose;
}

// ---------------------------------------------------------------------------------------------
// Robots.
struct Robot
{
  KinematicModel model;
  RobotConfig config;
};

Robot loadRobot(const std::string& urdf, const std::string& yaml)
{
  KinematicModel model = KinematicModel::fromUrdfFile(urdf);
  RobotConfig config = parseRobotConfig(loadYamlFile(yaml), model);
  return { std::move(model), std::move(config) };
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

Eigen::VectorXd randomConfiguration(const KinematicModel& model, std::mt19937& rng)
{
  Eigen::VectorXd q(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const Dof& dof = model.dofs()[i];
    const double lower = std::isfinite(dof.lower) ? dof.lower : -M_PI;
    const double upper = std::isfinite(dof.upper) ? dof.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

// Two links "a" and "b" on fixed joints: the tests then place them by writing the link poses of
// the state directly (compute() reads nothing else).
KinematicModel twoLinkModel()
{
  return KinematicModel::fromUrdfString(R"(<robot name="two">
      <link name="root"/><link name="a"/><link name="b"/>
      <joint name="ja" type="fixed"><parent link="root"/><child link="a"/></joint>
      <joint name="jb" type="fixed"><parent link="root"/><child link="b"/></joint>
    </robot>)");
}

Primitive capsule(const Vector3d& a, const Vector3d& b, double radius)
{
  Primitive p;
  p.a = a;
  p.b = b;
  p.radius = radius;
  return p;
}

Primitive sphere(const Vector3d& centre, double radius)
{
  Primitive p;
  p.is_sphere = true;
  p.a = p.b = centre;
  p.radius = radius;
  return p;
}

Segment segment(const KinematicModel& model, const std::string& link, const Primitive& coarse,
                std::vector<Primitive> fine = {})
{
  Segment s;
  s.link = link;
  s.link_index = model.linkIndex(link);
  s.coarse = coarse;
  s.fine = fine.empty() ? std::vector<Primitive>{ coarse } : std::move(fine);
  return s;
}

const Zones kZones{ 0.100, 0.050, 0.003 };

// One pair (segment "a" against segment "b"), primitives given in the link frames, link poses
// given explicitly.
struct PairFixture
{
  KinematicModel model = twoLinkModel();
  CapsuleModel capsules;
  KinematicState state;

  PairFixture(const Segment& a, const Segment& b) : state(model.makeState())
  {
    capsules.segments = { a, b };
    capsules.pairs = { { 0, 1 } };
  }
  SelfDistanceResult run(const Eigen::Isometry3d& pose_a = Eigen::Isometry3d::Identity(),
                         const Eigen::Isometry3d& pose_b = Eigen::Isometry3d::Identity())
  {
    state.link_poses[model.linkIndex("a")] = pose_a;
    state.link_poses[model.linkIndex("b")] = pose_b;
    SelfDistanceCalculator self_distance(model, capsules, kZones);
    SelfDistanceResult result = self_distance.makeResult();
    self_distance.compute(state, result);
    return result;
  }
};

// Checks the invariants of a reported pair against the geometry: the witness points on the two
// surfaces, point_b - point_a = distance * normal with a unit normal, local points consistent.
void expectConsistent(const PairDistance& pd, const CapsuleModel& capsules, const KinematicState& state)
{
  ASSERT_GE(pd.pair, 0);
  const Segment& sa = capsules.segments[pd.segment_a];
  const Segment& sb = capsules.segments[pd.segment_b];
  EXPECT_EQ(pd.link_a, sa.link_index);
  EXPECT_EQ(pd.link_b, sb.link_index);
  const Primitive& pa = pd.primitive_a < 0 ? sa.coarse : sa.fine[pd.primitive_a];
  const Primitive& pb = pd.primitive_b < 0 ? sb.coarse : sb.fine[pd.primitive_b];
  const Eigen::Isometry3d& pose_a = state.link_poses[pd.link_a];
  const Eigen::Isometry3d& pose_b = state.link_poses[pd.link_b];
  const WorldPrimitive wa = toWorld(pa, pose_a);
  const WorldPrimitive wb = toWorld(pb, pose_b);
  EXPECT_NEAR(pd.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(oracleDistance(wa, wb), pd.distance, kTol);
  EXPECT_NEAR(pointSegmentDistance(pd.point_a, wa.a, wa.b), wa.radius, kTol) << "point_a not on A's surface";
  EXPECT_NEAR(pointSegmentDistance(pd.point_b, wb.a, wb.b), wb.radius, kTol) << "point_b not on B's surface";
  EXPECT_LT((pd.point_b - pd.point_a - pd.distance * pd.normal).norm(), kTol);
  EXPECT_LT((pose_a * pd.point_a_local - pd.point_a).norm(), 1e-12);
  EXPECT_LT((pose_b * pd.point_b_local - pd.point_b).norm(), 1e-12);
  EXPECT_NEAR(pd.p().norm(), std::max(pd.distance, 0.0), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The closed form of the core against the oracle.

// Random segment pairs including the degenerate families: zero length, parallel, collinear
// overlapping, intersecting.
std::pair<std::pair<Vector3d, Vector3d>, std::pair<Vector3d, Vector3d>> randomSegments(std::mt19937& rng, int kind)
{
  Vector3d a0 = randomPoint(rng, 0.5), a1 = randomPoint(rng, 0.5);
  Vector3d b0 = randomPoint(rng, 0.5), b1 = randomPoint(rng, 0.5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (kind)
  {
    case 1:  // A a point
      a1 = a0;
      break;
    case 2:  // both points
      a1 = a0;
      b1 = b0;
      break;
    case 3:  // parallel
      b1 = b0 + u(rng) * (a1 - a0);
      break;
    case 4:  // collinear, overlapping
      b0 = a0 + 0.5 * u(rng) * (a1 - a0);
      b1 = a0 + (1.0 + 0.5 * u(rng)) * (a1 - a0);
      break;
    case 5:  // crossing at a common point
    {
      const Vector3d x = a0 + 0.5 * (1.0 + u(rng)) * (a1 - a0);
      const Vector3d dir = randomPoint(rng, 0.5);
      b0 = x - 0.5 * (1.0 + u(rng)) * dir;
      b1 = x + 0.5 * (1.0 + u(rng)) * dir;
      break;
    }
    default:
      break;
  }
  return { { a0, a1 }, { b0, b1 } };
}

TEST(SegmentDistance, ClosedFormMatchesEricson)
{
  std::mt19937 rng(1);
  for (int i = 0; i < 60000; ++i)
  {
    const int kind = i % 6;
    const auto seg = randomSegments(rng, kind);
    double s, t;
    Vector3d c1, c2;
    const double expected = std::sqrt(closestPtSegmentSegment(seg.first.first, seg.first.second, seg.second.first,
                                                              seg.second.second, s, t, c1, c2));
    const SegmentClosestPoints got =
        closestPointsSegmentSegment(seg.first.first, seg.first.second, seg.second.first, seg.second.second);
    ASSERT_NEAR(got.distance, expected, 1e-12) << "kind " << kind << " sample " << i;
    ASSERT_NEAR((got.point_b - got.point_a).norm(), got.distance, 1e-15);
    // The points lie on their segments at the reported parameters.
    ASSERT_LT((seg.first.first + got.s * (seg.first.second - seg.first.first) - got.point_a).norm(), 1e-15);
    ASSERT_LT((seg.second.first + got.t * (seg.second.second - seg.second.first) - got.point_b).norm(), 1e-15);
    if (kind == 0)  // generic position: the closest points are unique
    {
      ASSERT_LT((got.point_a - c1).norm(), 1e-9);
      ASSERT_LT((got.point_b - c2).norm(), 1e-9);
    }
  }
}

TEST(SegmentDistance, NearlyParallelInteriorMinimum)
{
  // Two segments 1 m long at 1e-7 rad, 0.1 m apart, crossing in projection at their middle: the
  // minimum is interior; the edges alone would be 5e-8 m too far.
  for (const double angle : { 1e-5, 1e-7, 1e-9, 1e-11 })
  {
    const Vector3d a0(0, 0, 0), a1(1, 0, 0);
    const Vector3d b0(0, -0.5 * std::sin(angle), 0.1), b1(std::cos(angle), 0.5 * std::sin(angle), 0.1);
    const SegmentClosestPoints got = closestPointsSegmentSegment(a0, a1, b0, b1);
    EXPECT_NEAR(got.distance, 0.1, 1e-12) << "angle " << angle;
  }
}

TEST(SegmentDistance, ContactNormalRules)
{
  // Separated core points: the direction between them.
  EXPECT_LT((contactNormal(Vector3d(0, 0, 0), Vector3d(0, 0, 2), Vector3d::UnitX(), Vector3d::UnitY()) -
             Vector3d::UnitZ())
                .norm(),
            1e-15);
  // Coinciding core points, crossing axes: the cross product of the axes.
  const Vector3d n = contactNormal(Vector3d(1, 1, 1), Vector3d(1, 1, 1), Vector3d(2, 0, 0), Vector3d(1, 1, 0));
  EXPECT_NEAR(std::abs(n.dot(Vector3d::UnitZ())), 1.0, 1e-12);
  // Coinciding, parallel axes: a unit perpendicular of the axis.
  const Vector3d axis(1, 2, 3);
  const Vector3d m = contactNormal(Vector3d::Zero(), Vector3d::Zero(), axis, -2.0 * axis);
  EXPECT_NEAR(m.norm(), 1.0, 1e-12);
  EXPECT_NEAR(m.dot(axis), 0.0, 1e-12);
  // A point on an axis: a perpendicular of that axis.
  const Vector3d k = contactNormal(Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), axis);
  EXPECT_NEAR(k.norm(), 1.0, 1e-12);
  EXPECT_NEAR(k.dot(axis), 0.0, 1e-12);
  // Two coinciding points: still a unit vector.
  EXPECT_NEAR(contactNormal(Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero()).norm(), 1.0,
              1e-15);
}

// ---------------------------------------------------------------------------------------------
// FCL 0.7 conventions, checked against the oracle (the self distance relies on them).

struct FclShape
{
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d local;  // FCL shape frame in the primitive's frame
};

FclShape fclShape(const Primitive& p)
{
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  if (p.is_sphere)
  {
    local.translation() = p.a;
    return { std::make_shared<fcl::Sphered>(p.radius), local };
  }
  local.translation() = 0.5 * (p.a + p.b);
  local.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), p.b - p.a).toRotationMatrix();
  return { std::make_shared<fcl::Capsuled>(p.radius, (p.b - p.a).norm()), local };
}

// Through the generic fcl::distance() (direct = false) or FCL's capsule/sphere routines called
// directly, as self_distance.cpp does (direct = true).
double fclDistance(const Primitive& pa, const Eigen::Isometry3d& pose_a, const Primitive& pb,
                   const Eigen::Isometry3d& pose_b, Vector3d& point_a, Vector3d& point_b, bool direct = false)
{
  const FclShape sa = fclShape(pa);
  const FclShape sb = fclShape(pb);
  const fcl::Transform3d tf_a = pose_a * sa.local;
  const fcl::Transform3d tf_b = pose_b * sb.local;
  if (direct)
  {
    double d = 0.0;
    if (!pa.is_sphere && !pb.is_sphere)
      fcl::detail::capsuleCapsuleDistance(static_cast<const fcl::Capsuled&>(*sa.geometry), tf_a,
                                          static_cast<const fcl::Capsuled&>(*sb.geometry), tf_b, &d, &point_a, &point_b);
    else if (pa.is_sphere && !pb.is_sphere)
      fcl::detail::sphereCapsuleDistance(static_cast<const fcl::Sphered&>(*sa.geometry), tf_a,
                                         static_cast<const fcl::Capsuled&>(*sb.geometry), tf_b, &d, &point_a, &point_b);
    else if (!pa.is_sphere && pb.is_sphere)
      fcl::detail::sphereCapsuleDistance(static_cast<const fcl::Sphered&>(*sb.geometry), tf_b,
                                         static_cast<const fcl::Capsuled&>(*sa.geometry), tf_a, &d, &point_b, &point_a);
    else
      fcl::detail::sphereSphereDistance(static_cast<const fcl::Sphered&>(*sa.geometry), tf_a,
                                        static_cast<const fcl::Sphered&>(*sb.geometry), tf_b, &d, &point_a, &point_b);
    return d;
  }
  fcl::CollisionObjectd oa(sa.geometry, tf_a);
  fcl::CollisionObjectd ob(sb.geometry, tf_b);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  fcl::DistanceResultd result;
  fcl::distance(&oa, &ob, request, result);
  point_a = result.nearest_points[0];
  point_b = result.nearest_points[1];
  return result.min_distance;
}

Primitive randomPrimitive(std::mt19937& rng, bool is_sphere)
{
  std::uniform_real_distribution<double> radius(0.01, 0.1);
  return is_sphere ? sphere(randomPoint(rng, 0.2), radius(rng))
                   : capsule(randomPoint(rng, 0.2), randomPoint(rng, 0.2), radius(rng));
}

// Separated pairs of every shape combination at random, rotated and translated poses: FCL's
// distance and its nearest points are the oracle's, in the root frame (FCL 0.5 reported some
// of them in the shapes' local frames; 0.7 must not).
TEST(FclConventions, NearestPointsAreInTheRootFrame)
{
  std::mt19937 rng(2);
  int checked[2][2] = { { 0, 0 }, { 0, 0 } };
  for (int i = 0; i < 20000; ++i)
  {
    const bool sphere_a = (i % 4) & 1, sphere_b = (i % 4) & 2;
    const Primitive pa = randomPrimitive(rng, sphere_a);
    const Primitive pb = randomPrimitive(rng, sphere_b);
    const Eigen::Isometry3d pose_a = randomPose(rng), pose_b = randomPose(rng);
    const WorldPrimitive wa = toWorld(pa, pose_a), wb = toWorld(pb, pose_b);
    Vector3d core_a, core_b;
    const double expected = oracleDistance(wa, wb, &core_a, &core_b);
    if (expected < 1e-6)
      continue;  // contact is tested separately
    for (const bool direct : { false, true })
    {
      Vector3d point_a, point_b;
      const double got = fclDistance(pa, pose_a, pb, pose_b, point_a, point_b, direct);
      SCOPED_TRACE(std::string(direct ? "direct" : "fcl::distance") + " sphere_a " + std::to_string(sphere_a) +
                   " sphere_b " + std::to_string(sphere_b));
      ASSERT_NEAR(got, expected, kTol);
      const Vector3d n = (core_b - core_a).normalized();
      ASSERT_LT((point_a - (core_a + wa.radius * n)).norm(), 1e-7);
      ASSERT_LT((point_b - (core_b - wb.radius * n)).norm(), 1e-7);
    }
    ++checked[sphere_a][sphere_b];
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      EXPECT_GT(checked[a][b], 1000) << a << b;
}

// What FCL 0.7 returns for primitives that intersect (non-signed distance request): capsules a
// signed distance, sphere pairs only -1. If this changes with an FCL upgrade, revisit the
// contact handling of self_distance.cpp.
TEST(FclConventions, ContactAnswers)
{
  Vector3d pa, pb;
  const Eigen::Isometry3d id = Eigen::Isometry3d::Identity();
  for (const bool direct : { false, true })
  {
    SCOPED_TRACE(direct ? "direct" : "fcl::distance");
    // Capsules crossing at 0.02 m axis distance, radii 0.05 + 0.04: signed distance -0.07.
    EXPECT_NEAR(fclDistance(capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.05), id,
                            capsule(Vector3d(0, -1, 0.02), Vector3d(0, 1, 0.02), 0.04), id, pa, pb, direct),
                -0.07, 1e-12);
    // Sphere centre 0.02 m from a capsule axis: FCL's sentinel, whichever comes first.
    EXPECT_EQ(fclDistance(sphere(Vector3d(0, 0, 0.02), 0.05), id, capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.04),
                          id, pa, pb, direct),
              -1.0);
    EXPECT_EQ(fclDistance(capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.04), id, sphere(Vector3d(0, 0, 0.02), 0.05),
                          id, pa, pb, direct),
              -1.0);
    EXPECT_EQ(fclDistance(sphere(Vector3d(0, 0, 0.02), 0.05), id, sphere(Vector3d(0, 0, 0), 0.04), id, pa, pb, direct),
              -1.0);
  }
}

// The generic fcl::distance() allocates nothing for these shapes, but with signed distance
// enabled it takes libccd's GJK/EPA, which does (the reason self_distance.cpp never asks for it).
TEST(FclConventions, HeapUseOfTheGenericDistance)
{
  if (!sca_test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under the address sanitizer";
  const FclShape sa = fclShape(capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.05));
  const FclShape sb = fclShape(sphere(Vector3d(0, 0, 0.02), 0.05));
  fcl::CollisionObjectd oa(sa.geometry, sa.local);
  fcl::CollisionObjectd ob(sb.geometry, sb.local);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  fcl::DistanceResultd result;
  sca_test::startCountingAllocations();
  fcl::distance(&oa, &ob, request, result);
  EXPECT_EQ(sca_test::stopCountingAllocations(), 0);
  request.enable_signed_distance = true;
  result.clear();
  sca_test::startCountingAllocations();
  fcl::distance(&oa, &ob, request, result);
  EXPECT_GT(sca_test::stopCountingAllocations(), 0);
}

// ---------------------------------------------------------------------------------------------
// SelfDistanceCalculator on one pair: layers, counting, degenerate geometry.

TEST(SelfDistancePair, FarPairIsNeverEvaluatedOnTheFineModel)
{
  // Two parallel vertical capsules; fine models of 3 and 2 primitives inside the coarse ones.
  const KinematicModel model = twoLinkModel();
  const Segment a = segment(model, "a", capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 0.4), 0.1),
                            { capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 0.2), 0.09),
                              capsule(Vector3d(0, 0, 0.2), Vector3d(0, 0, 0.4), 0.08), sphere(Vector3d(0, 0, 0.1), 0.1) });
  const Segment b = segment(model, "b", capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 0.4), 0.05),
                            { capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 0.2), 0.05),
                              capsule(Vector3d(0, 0, 0.2), Vector3d(0, 0, 0.4), 0.04) });
  PairFixture fixture(a, b);
  Eigen::Isometry3d pose_b = Eigen::Isometry3d::Identity();

  // Coarse distance warning zone + 1 mm: coarse only.
  pose_b.translation() = Vector3d(0.1 + 0.05 + kZones.warning_zone + 0.001, 0, 0);
  SelfDistanceResult far = fixture.run(Eigen::Isometry3d::Identity(), pose_b);
  EXPECT_EQ(far.coarse_evaluations, 1);
  EXPECT_EQ(far.fine_evaluations, 0);
  EXPECT_TRUE(far.pairs.empty());
  EXPECT_EQ(far.minimum.layer, Layer::Coarse);
  EXPECT_EQ(far.minimum.primitive_a, -1);
  EXPECT_NEAR(far.minimum.distance, kZones.warning_zone + 0.001, 1e-12);
  EXPECT_EQ(far.zone, Zone::Free);
  expectConsistent(far.minimum, fixture.capsules, fixture.state);

  // Warning zone - 1 mm: fine x fine, 3 x 2 narrow-phase calls, the minimum over them.
  pose_b.translation() = Vector3d(0.1 + 0.05 + kZones.warning_zone - 0.001, 0, 0);
  SelfDistanceResult near = fixture.run(Eigen::Isometry3d::Identity(), pose_b);
  EXPECT_EQ(near.coarse_evaluations, 1);
  EXPECT_EQ(near.fine_evaluations, 6);
  ASSERT_EQ(near.pairs.size(), 1u);
  EXPECT_EQ(near.pairs[0].layer, Layer::Fine);
  EXPECT_EQ(near.minimum.layer, Layer::Fine);
  // Fine minimum: a's sphere (r 0.1) against b's lower capsule (r 0.05) = the coarse distance.
  EXPECT_EQ(near.minimum.primitive_a, 2);
  EXPECT_EQ(near.minimum.primitive_b, 0);
  EXPECT_NEAR(near.minimum.distance, kZones.warning_zone - 0.001, 1e-12);
  EXPECT_EQ(near.zone, Zone::Warning);
  expectConsistent(near.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, ParallelCapsules)
{
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.05)),
                      segment(model, "b", capsule(Vector3d(0, 0, 0.5), Vector3d(0, 0, 1.5), 0.03)));
  Eigen::Isometry3d pose_b = Eigen::Isometry3d::Identity();
  pose_b.translation() = Vector3d(0.0, 0.12, 0.0);
  const SelfDistanceResult r = fixture.run(Eigen::Isometry3d::Identity(), pose_b);
  EXPECT_NEAR(r.minimum.distance, 0.12 - 0.08, 1e-12);
  EXPECT_LT((r.minimum.normal - Vector3d::UnitY()).norm(), 1e-12);
  // Any point of the overlap z in [0.5, 1] is a closest point.
  EXPECT_GE(r.minimum.point_a.z(), 0.5 - 1e-12);
  EXPECT_LE(r.minimum.point_a.z(), 1.0 + 1e-12);
  EXPECT_EQ(r.zone, Zone::Yellow);
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, CollinearOverlappingCapsulesIntersect)
{
  // Core segments on one line and overlapping: depth = sum of radii, normal perpendicular to it.
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(0, 0, 0), Vector3d(1, 1, 0), 0.05)),
                      segment(model, "b", capsule(Vector3d(0.5, 0.5, 0), Vector3d(2, 2, 0), 0.03)));
  const SelfDistanceResult r = fixture.run();
  EXPECT_NEAR(r.minimum.distance, -0.08, 1e-12);
  EXPECT_NEAR(r.minimum.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(r.minimum.normal.dot(Vector3d(1, 1, 0).normalized()), 0.0, 1e-12);
  EXPECT_EQ(r.zone, Zone::Red);
  EXPECT_EQ(r.minimum.p(), Vector3d::Zero());
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, CrossingAxesIntersect)
{
  // Axes crossing at a point: the normal is the cross product of the axes (up to sign).
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(-0.3, 0, 0), Vector3d(0.3, 0, 0), 0.05)),
                      segment(model, "b", capsule(Vector3d(0, -0.3, 0), Vector3d(0, 0.3, 0), 0.04)));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Vector3d(0.2, -0.1, 0.9);
  const SelfDistanceResult r = fixture.run(pose, pose);
  EXPECT_NEAR(r.minimum.distance, -0.09, 1e-12);
  EXPECT_NEAR(std::abs(r.minimum.normal.dot(pose.linear() * Vector3d::UnitZ())), 1.0, 1e-12);
  EXPECT_EQ(r.zone, Zone::Red);
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, PartialPenetrationKeepsTheSegmentDirection)
{
  // Crossing capsules 0.06 m apart with radii summing to 0.09: depth 0.03, normal along the gap.
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(-0.3, 0, 0), Vector3d(0.3, 0, 0), 0.05)),
                      segment(model, "b", capsule(Vector3d(0, -0.3, 0.06), Vector3d(0, 0.3, 0.06), 0.04)));
  const SelfDistanceResult r = fixture.run();
  EXPECT_NEAR(r.minimum.distance, -0.03, 1e-12);
  EXPECT_LT((r.minimum.normal - Vector3d::UnitZ()).norm(), 1e-12);
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, ZeroLengthCapsule)
{
  // A capsule with a == b (not declared a sphere) behaves as a sphere, separated and in contact.
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(0.1, 0.2, 0.3), Vector3d(0.1, 0.2, 0.3), 0.05)),
                      segment(model, "b", capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.04)));
  const SelfDistanceResult separated = fixture.run();
  EXPECT_NEAR(separated.minimum.distance, std::hypot(0.2, 0.3) - 0.09, 1e-12);
  expectConsistent(separated.minimum, fixture.capsules, fixture.state);

  Eigen::Isometry3d pose_a = Eigen::Isometry3d::Identity();
  pose_a.translation() = Vector3d(0.0, -0.2, -0.3);  // the point lands on b's axis
  const SelfDistanceResult on_axis = fixture.run(pose_a);
  EXPECT_NEAR(on_axis.minimum.distance, -0.09, 1e-12);
  EXPECT_NEAR(on_axis.minimum.normal.dot(Vector3d::UnitX()), 0.0, 1e-12);
  EXPECT_EQ(on_axis.zone, Zone::Red);
  expectConsistent(on_axis.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, SphereAgainstCapsule)
{
  const KinematicModel model = twoLinkModel();
  // Sphere as segment A, capsule as B, and the other way round: points on the right primitive.
  for (const bool sphere_first : { true, false })
  {
    const Segment s = segment(model, sphere_first ? "a" : "b", sphere(Vector3d(0, 0, 0), 0.05));
    const Segment c = segment(model, sphere_first ? "b" : "a", capsule(Vector3d(-0.5, 0, 0), Vector3d(0.5, 0, 0), 0.04));
    PairFixture fixture(sphere_first ? s : c, sphere_first ? c : s);
    Eigen::Isometry3d sphere_pose = Eigen::Isometry3d::Identity();
    for (const double height : { 0.2, 0.07, 0.02, 0.0 })  // separated, penetrating, centre on the axis
    {
      sphere_pose.translation() = Vector3d(0.1, 0.0, height);
      const SelfDistanceResult r =
          sphere_first ? fixture.run(sphere_pose) : fixture.run(Eigen::Isometry3d::Identity(), sphere_pose);
      EXPECT_NEAR(r.minimum.distance, height - 0.09, 1e-12) << "height " << height << " sphere_first " << sphere_first;
      EXPECT_EQ(r.zone, kZones.classify(height - 0.09));
      if (height > 0.0)
      {
        const Vector3d a_to_b = sphere_first ? Vector3d(-Vector3d::UnitZ()) : Vector3d(Vector3d::UnitZ());
        EXPECT_LT((r.minimum.normal - a_to_b).norm(), 1e-12) << "height " << height;
      }
      else
      {
        EXPECT_NEAR(r.minimum.normal.dot(Vector3d::UnitX()), 0.0, 1e-12);  // perpendicular to the axis
      }
      expectConsistent(r.minimum, fixture.capsules, fixture.state);
    }
  }
}

TEST(SelfDistancePair, CoincidentSpheres)
{
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", sphere(Vector3d(0.3, 0, 0), 0.05)),
                      segment(model, "b", sphere(Vector3d(0.3, 0, 0), 0.02)));
  const SelfDistanceResult r = fixture.run();
  EXPECT_NEAR(r.minimum.distance, -0.07, 1e-12);
  EXPECT_NEAR(r.minimum.normal.norm(), 1.0, 1e-12);
  EXPECT_EQ(r.zone, Zone::Red);
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, ExactContact)
{
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.05)),
                      segment(model, "b", capsule(Vector3d(0.125, -1, 0.5), Vector3d(0.125, 1, 0.5), 0.075)));
  const SelfDistanceResult r = fixture.run();
  EXPECT_NEAR(r.minimum.distance, 0.0, 1e-12);
  EXPECT_LT((r.minimum.normal - Vector3d::UnitX()).norm(), 1e-9);
  EXPECT_EQ(r.zone, Zone::Red);
  expectConsistent(r.minimum, fixture.capsules, fixture.state);
}

TEST(SelfDistancePair, NoPairsGivesInfiniteFreeResult)
{
  const KinematicModel model = twoLinkModel();
  CapsuleModel capsules;
  capsules.segments = { segment(model, "a", sphere(Vector3d::Zero(), 0.1)) };
  SelfDistanceCalculator self_distance(model, capsules, kZones);
  SelfDistanceResult result = self_distance.makeResult();
  self_distance.compute(model.makeState(), result);
  EXPECT_TRUE(std::isinf(result.minimum.distance));
  EXPECT_EQ(result.minimum.pair, -1);
  EXPECT_EQ(result.zone, Zone::Free);
  EXPECT_EQ(result.coarse_evaluations, 0);
}

// A distance that is not a number (a pose gone NaN) is never dropped as "far": it becomes the
// minimum, and its zone is red. (NaN compares false with everything: a plain minimum skips it.)
TEST(SelfDistancePair, NotANumberIsTheMinimumAndRed)
{
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.05)),
                      segment(model, "b", capsule(Vector3d(0.5, -1, 0.5), Vector3d(0.5, 1, 0.5), 0.05)));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(std::nan(""), 0.0, 0.0);
  const SelfDistanceResult r = fixture.run(pose);
  EXPECT_TRUE(std::isnan(r.minimum.distance));
  EXPECT_EQ(r.minimum.pair, 0);
  EXPECT_EQ(r.zone, Zone::Red);
  EXPECT_EQ(kZones.classify(std::nan("")), Zone::Red);
  EXPECT_EQ(kZones.classify(-std::numeric_limits<double>::infinity()), Zone::Red);
  EXPECT_EQ(kZones.classify(std::numeric_limits<double>::infinity()), Zone::Free);
}

TEST(SelfDistancePair, RefusesBadInput)
{
  const KinematicModel model = twoLinkModel();
  CapsuleModel capsules;
  capsules.segments = { segment(model, "a", sphere(Vector3d::Zero(), 0.1)), segment(model, "b", sphere(Vector3d::Zero(), 0.1)) };
  capsules.pairs = { { 0, 1 } };
  EXPECT_THROW((SelfDistanceCalculator{ model, capsules, Zones{ 0.05, 0.1, 0.003 } }), ConfigError);  // yellow > warning
  CapsuleModel bad_link = capsules;
  bad_link.segments[1].link_index = 17;
  EXPECT_THROW((SelfDistanceCalculator{ model, bad_link, kZones }), std::invalid_argument);
  CapsuleModel bad_pair = capsules;
  bad_pair.pairs = { { 0, 2 } };
  EXPECT_THROW((SelfDistanceCalculator{ model, bad_pair, kZones }), std::invalid_argument);

  SelfDistanceCalculator self_distance(model, capsules, kZones);
  EXPECT_THROW(self_distance.setZones(Zones{ 0.1, 0.05, 0.0 }), ConfigError);  // red must be > 0
  EXPECT_EQ(self_distance.zones().warning_zone, kZones.warning_zone);
  KinematicState wrong = model.makeState();
  wrong.link_poses.pop_back();
  SelfDistanceResult result = self_distance.makeResult();
  EXPECT_THROW(self_distance.compute(wrong, result), std::invalid_argument);
}

TEST(SelfDistancePair, SetZonesChangesTheLayerAndZone)
{
  const KinematicModel model = twoLinkModel();
  PairFixture fixture(segment(model, "a", sphere(Vector3d::Zero(), 0.05)),
                      segment(model, "b", sphere(Vector3d(0.2, 0, 0), 0.05)));  // 0.1 apart
  fixture.state.link_poses.assign(fixture.state.link_poses.size(), Eigen::Isometry3d::Identity());
  SelfDistanceCalculator self_distance(fixture.model, fixture.capsules, kZones);
  SelfDistanceResult result = self_distance.makeResult();
  self_distance.compute(fixture.state, result);
  EXPECT_EQ(result.zone, Zone::Free);  // 0.1 is not inside a 0.1 warning zone
  EXPECT_EQ(result.fine_evaluations, 0);
  self_distance.setZones(Zones{ 0.2, 0.15, 0.01 });
  self_distance.compute(fixture.state, result);
  EXPECT_EQ(result.zone, Zone::Yellow);
  EXPECT_EQ(result.fine_evaluations, 1);
}

// ---------------------------------------------------------------------------------------------
// SelfDistanceCalculator on a whole robot against brute force.

struct BruteForce
{
  double distance = std::numeric_limits<double>::infinity();
  int pair = -1;
  int primitive_a = -1;
  int primitive_b = -1;
};

// The fine x fine minimum of one pair.
BruteForce bruteForcePair(const CapsuleModel& capsules, const KinematicState& state, int k)
{
  BruteForce best;
  const Segment& sa = capsules.segments[capsules.pairs[k].a];
  const Segment& sb = capsules.segments[capsules.pairs[k].b];
  for (std::size_t i = 0; i < sa.fine.size(); ++i)
    for (std::size_t j = 0; j < sb.fine.size(); ++j)
    {
      const double d = oracleDistance(toWorld(sa.fine[i], state.link_poses[sa.link_index]),
                                      toWorld(sb.fine[j], state.link_poses[sb.link_index]));
      if (d < best.distance)
        best = { d, k, static_cast<int>(i), static_cast<int>(j) };
    }
  return best;
}

double coarseOracle(const CapsuleModel& capsules, const KinematicState& state, int k)
{
  const Segment& sa = capsules.segments[capsules.pairs[k].a];
  const Segment& sb = capsules.segments[capsules.pairs[k].b];
  return oracleDistance(toWorld(sa.coarse, state.link_poses[sa.link_index]),
                        toWorld(sb.coarse, state.link_poses[sb.link_index]));
}

// The two-layer scheme equals brute force only if every fine primitive lies inside its coarse
// one (then the coarse distance is a lower bound of the fine one). A capsule F lies in a capsule
// C iff both end points of F's segment are within r_C - r_F of C's segment.
void expectCoarseEnclosesFine(const CapsuleModel& capsules)
{
  for (const Segment& s : capsules.segments)
    for (std::size_t i = 0; i < s.fine.size(); ++i)
    {
      const Primitive& f = s.fine[i];
      const double slack = s.coarse.radius - f.radius;
      EXPECT_LE(pointSegmentDistance(f.a, s.coarse.a, s.coarse.b), slack + 1e-12) << s.link << " fine[" << i << "]";
      EXPECT_LE(pointSegmentDistance(f.b, s.coarse.a, s.coarse.b), slack + 1e-12) << s.link << " fine[" << i << "]";
    }
}

void runBruteForceComparison(const Robot& robot, int configurations, unsigned seed)
{
  const CapsuleModel& capsules = robot.config.capsules;
  SelfDistanceCalculator self_distance(robot.model, capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  std::mt19937 rng(seed);
  const double warning = robot.config.zones.warning_zone;
  int inside_warning = 0, ties = 0, fine_pairs = 0;
  for (int c = 0; c < configurations; ++c)
  {
    robot.model.forwardKinematics(randomConfiguration(robot.model, rng), state);
    self_distance.compute(state, result);
    SCOPED_TRACE("configuration " + std::to_string(c));

    // The oracle: every pair fine x fine; which pairs are inside the warning zone on coarse.
    BruteForce best;
    std::vector<int> expected_listed;
    long expected_fine = 0;
    for (int k = 0; k < static_cast<int>(capsules.pairs.size()); ++k)
    {
      const BruteForce pair_best = bruteForcePair(capsules, state, k);
      if (pair_best.distance < best.distance)
        best = pair_best;
      const double coarse = coarseOracle(capsules, state, k);
      ASSERT_GT(std::abs(coarse - warning), kTol) << "a coarse distance on the warning boundary; change the seed";
      if (coarse < warning)
      {
        expected_listed.push_back(k);
        expected_fine += static_cast<long>(capsules.segments[capsules.pairs[k].a].fine.size() *
                                           capsules.segments[capsules.pairs[k].b].fine.size());
      }
    }

    // Counting: one coarse call per pair, fine calls only for the pairs inside the warning zone.
    ASSERT_EQ(result.coarse_evaluations, static_cast<int>(capsules.pairs.size()));
    ASSERT_EQ(result.fine_evaluations, expected_fine);
    ASSERT_EQ(result.pairs.size(), expected_listed.size());
    for (std::size_t i = 0; i < expected_listed.size(); ++i)
    {
      const PairDistance& pd = result.pairs[i];
      ASSERT_EQ(pd.pair, expected_listed[i]);
      ASSERT_EQ(pd.layer, Layer::Fine);
      const BruteForce pair_best = bruteForcePair(capsules, state, pd.pair);
      ASSERT_NEAR(pd.distance, pair_best.distance, kTol);
      expectConsistent(pd, capsules, state);
    }
    fine_pairs += static_cast<int>(result.pairs.size());

    if (best.distance < warning)
    {
      // Inside the warning zone the two layers must find exactly the brute-force minimum.
      ++inside_warning;
      ASSERT_NEAR(result.minimum.distance, best.distance, kTol);
      ASSERT_EQ(result.minimum.layer, Layer::Fine);
      if (result.minimum.pair != best.pair || result.minimum.primitive_a != best.primitive_a ||
          result.minimum.primitive_b != best.primitive_b)
      {
        // Only a tie may pick another pair: the pair it picked must be as near by the oracle.
        const Segment& sa = capsules.segments[capsules.pairs[result.minimum.pair].a];
        const Segment& sb = capsules.segments[capsules.pairs[result.minimum.pair].b];
        const double claimed = oracleDistance(
            toWorld(sa.fine[result.minimum.primitive_a], state.link_poses[sa.link_index]),
            toWorld(sb.fine[result.minimum.primitive_b], state.link_poses[sb.link_index]));
        ASSERT_NEAR(claimed, best.distance, kTol) << "picked pair " << result.minimum.pair << ", brute force "
                                                  << best.pair;
        ++ties;
      }
      ASSERT_EQ(result.zone, robot.config.zones.classify(best.distance));
    }
    else
    {
      // Outside it the coarse distances answer: a lower bound of the fine minimum, zone free.
      ASSERT_LE(result.minimum.distance, best.distance + kTol);
      ASSERT_GE(result.minimum.distance, warning - kTol);
      ASSERT_EQ(result.zone, Zone::Free);
    }
    if (result.minimum.pair >= 0)
      expectConsistent(result.minimum, capsules, state);
    if (::testing::Test::HasFatalFailure() || ::testing::Test::HasFailure())
      return;
  }
  std::cout << "[          ] " << configurations << " configurations, " << inside_warning
            << " with the minimum inside the warning zone, " << fine_pairs << " fine pairs, " << ties << " ties\n";
  // The comparison must not be vacuous.
  EXPECT_GT(inside_warning, configurations / 5);
}

TEST(SelfDistanceRobot, TestRobotCoarseEnclosesFine)
{
  const Robot robot = loadRobot(kTestUrdf, kTestYaml);
  expectCoarseEnclosesFine(robot.config.capsules);
}

TEST(SelfDistanceRobot, TestRobotMatchesBruteForce)
{
  const Robot robot = loadRobot(kTestUrdf, kTestYaml);
  // The exclusion list and adjacency work: the excluded pair is not among the checked ones.
  const int head = robot.config.capsules.segmentIndex("head");
  const int l_hand = robot.config.capsules.segmentIndex("l_hand");
  for (const SegmentPair& p : robot.config.capsules.pairs)
    EXPECT_FALSE((p.a == head && p.b == l_hand) || (p.a == l_hand && p.b == head));
  runBruteForceComparison(robot, 10000, 3);
}

TEST(SelfDistanceRobot, HumanoidCoarseEnclosesFine)
{
  if (!exists(kHumanoidUrdf) || !exists(kHumanoidYaml))
    GTEST_SKIP() << "urdf/humanoid.urdf or config/humanoid.yaml missing";
  const Robot robot = loadRobot(kHumanoidUrdf, kHumanoidYaml);
  expectCoarseEnclosesFine(robot.config.capsules);
}

TEST(SelfDistanceRobot, HumanoidMatchesBruteForce)
{
  if (!exists(kHumanoidUrdf) || !exists(kHumanoidYaml))
    GTEST_SKIP() << "urdf/humanoid.urdf or config/humanoid.yaml missing";
  const Robot robot = loadRobot(kHumanoidUrdf, kHumanoidYaml);
  runBruteForceComparison(robot, 10000, 4);
}

TEST(SelfDistanceRobot, NoHeapAllocationPerCycle)
{
  if (!sca_test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under the address sanitizer";
  const Robot robot = loadRobot(kTestUrdf, kTestYaml);
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  std::mt19937 rng(5);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 500; ++i)
    configurations.push_back(randomConfiguration(robot.model, rng));
  long max_listed = 0, contacts = 0, allocations = 0;
  for (const Eigen::VectorXd& q : configurations)
  {
    robot.model.forwardKinematics(q, state);
    sca_test::startCountingAllocations();
    self_distance.compute(state, result);
    allocations += sca_test::stopCountingAllocations();
    max_listed = std::max<long>(max_listed, static_cast<long>(result.pairs.size()));
    contacts += result.minimum.distance <= 0.0;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(max_listed, 2);  // the cycles did go through the fine model
  EXPECT_GT(contacts, 0);    // and through the contact branch
}

// ---------------------------------------------------------------------------------------------
// The humanoid postures the rostest and the benchmark use (test/integration/self_distance.cpp,
// test/benchmark/self_distance_benchmark.cpp): checked here on the core first.

void setDof(const KinematicModel& model, Eigen::VectorXd& q, const std::string& name, double value)
{
  const int dof = model.dofIndex(name);
  ASSERT_GE(dof, 0) << name;
  q[dof] = value;
}

bool isPair(const CapsuleModel& capsules, const PairDistance& pd, const std::string& x, const std::string& y)
{
  if (pd.pair < 0)
    return false;
  const std::string& a = capsules.segments[pd.segment_a].link;
  const std::string& b = capsules.segments[pd.segment_b].link;
  return (a == x && b == y) || (a == y && b == x);
}

TEST(SelfDistanceRobot, HumanoidRestPostureIsOutsideTheYellowZone)
{
  if (!exists(kHumanoidUrdf) || !exists(kHumanoidYaml))
    GTEST_SKIP() << "urdf/humanoid.urdf or config/humanoid.yaml missing";
  const Robot robot = loadRobot(kHumanoidUrdf, kHumanoidYaml);
  SelfDistanceCalculator calculator(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = calculator.makeResult();
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(robot.config.rest_posture, state);
  calculator.compute(state, result);
  EXPECT_GE(result.minimum.distance, robot.config.zones.yellow_zone);
  EXPECT_LE(result.zone, Zone::Warning);
}

// The forearm-against-thigh posture: rest posture with l_shoulder_pitch 0.1, l_shoulder_roll 0,
// l_shoulder_yaw 0, l_elbow -0.4. Found by a grid search from the rest posture over
// l_shoulder_pitch [-1, 1] and l_shoulder_roll [-0.5, 0.8] (steps 0.05) and l_elbow [-1.5, 0]
// (step 0.1), keeping the postures whose nearest pair is l_forearm-l_thigh and taking the one
// nearest to 20 mm (mid yellow zone).
TEST(SelfDistanceRobot, HumanoidForearmAgainstThigh)
{
  if (!exists(kHumanoidUrdf) || !exists(kHumanoidYaml))
    GTEST_SKIP() << "urdf/humanoid.urdf or config/humanoid.yaml missing";
  const Robot robot = loadRobot(kHumanoidUrdf, kHumanoidYaml);
  const CapsuleModel& capsules = robot.config.capsules;
  Eigen::VectorXd q = robot.config.rest_posture;
  setDof(robot.model, q, "l_shoulder_pitch", 0.1);
  setDof(robot.model, q, "l_shoulder_roll", 0.0);
  setDof(robot.model, q, "l_shoulder_yaw", 0.0);
  setDof(robot.model, q, "l_elbow", -0.4);
  SelfDistanceCalculator calculator(robot.model, capsules, robot.config.zones);
  SelfDistanceResult result = calculator.makeResult();
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(q, state);
  calculator.compute(state, result);
  EXPECT_TRUE(isPair(capsules, result.minimum, "l_forearm", "l_thigh"));
  EXPECT_TRUE(result.zone == Zone::Yellow || result.zone == Zone::Red);
  EXPECT_GE(result.pairs.size(), 3u);  // the benchmark's "near" posture needs >= 3

  // Marker colours: the segments of the nearest pair take its zone; a segment with no pair
  // inside the warning zone is free.
  SegmentZones zones;
  segmentZones(capsules, result, robot.config.zones, zones);
  EXPECT_EQ(zones.segment[capsules.segmentIndex("l_forearm")], result.zone);
  EXPECT_EQ(zones.segment[capsules.segmentIndex("l_thigh")], result.zone);
  EXPECT_EQ(zones.segment[capsules.segmentIndex("r_foot")], Zone::Free);
  // The fine primitive of the forearm nearest to the thigh carries the zone.
  EXPECT_EQ(zones.fine[capsules.segmentIndex("l_forearm")][result.minimum.segment_a == capsules.segmentIndex("l_forearm")
                                                              ? result.minimum.primitive_a
                                                              : result.minimum.primitive_b],
            result.zone);
}

TEST(SegmentZones, NearestPairPerSegmentAndPrimitive)
{
  const KinematicModel model = twoLinkModel();
  CapsuleModel capsules;
  capsules.segments = { segment(model, "a", capsule(Vector3d::Zero(), Vector3d::UnitZ(), 0.1),
                                { capsule(Vector3d::Zero(), 0.5 * Vector3d::UnitZ(), 0.1),
                                  capsule(0.5 * Vector3d::UnitZ(), Vector3d::UnitZ(), 0.1) }),
                        segment(model, "b", sphere(Vector3d::Zero(), 0.05)), segment(model, "root", sphere(Vector3d::Zero(), 0.05)) };
  capsules.pairs = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
  SelfDistanceResult result;
  PairDistance ab;  // a's second fine primitive 0.02 from b: yellow
  ab.pair = 0, ab.segment_a = 0, ab.segment_b = 1, ab.primitive_a = 1, ab.primitive_b = 0, ab.distance = 0.02;
  ab.layer = Layer::Fine;
  PairDistance a_root = ab;  // a's second primitive 0.08 from root: warning
  a_root.pair = 1, a_root.segment_b = 2, a_root.distance = 0.08;
  result.pairs = { ab, a_root };
  SegmentZones zones;
  segmentZones(capsules, result, kZones, zones);
  EXPECT_EQ(zones.segment[0], Zone::Yellow);
  EXPECT_EQ(zones.segment[1], Zone::Yellow);
  EXPECT_EQ(zones.segment[2], Zone::Warning);
  EXPECT_EQ(zones.fine[0][0], Zone::Free);
  EXPECT_EQ(zones.fine[0][1], Zone::Yellow);
  result.pairs.clear();
  segmentZones(capsules, result, kZones, zones);
  EXPECT_EQ(zones.segment[0], Zone::Free);
  EXPECT_EQ(zones.fine[0][1], Zone::Free);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
