// Capsule fitting of a URDF (include/self_collision_avoidance/fitting/capsule_fit.h): its geometry
// (one message per bad element, the rest read), and the robot level: path DOFs, rigid, neighbour
// (joint_groups_test.cpp has the groups) and inseparable pairs with the separation search, the
// rest posture and the pairs that keep it from being clear, effectors. The fitted model of
// urdf/humanoid.urdf is compared with the hand-written config/humanoid.yaml and the differences
// are printed.
#include "capsule_fit_helpers.h"

#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/robot_yaml.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using Eigen::Vector3d;
using namespace capsule_fit_test;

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

TEST(FitRobot, BadGeometryGetsOneMessagePerElementAndTheRestIsRead)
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
    capsules = sca::makeCapsuleModel(model, fittedSegments(kArmUrdf, model, fakeLoader));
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

TEST(FitRobot, RigidPairsAreThoseNoJointMoves)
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

TEST(FitRobot, PathDofsAreTheJointsBetweenTheLinks)
{
  ArmFixture f;
  auto names = [&](const std::string& a, const std::string& b) {
    std::vector<std::string> out;
    for (int d : sca::pathDofs(f.model, f.model.linkIndex(a), f.model.linkIndex(b)))
      out.push_back(f.model.dofs()[d].name);
    return out;
  };
  EXPECT_EQ(names("torso", "forearm"), std::vector<std::string>({"shoulder_pitch", "shoulder_roll", "elbow"}));
  EXPECT_EQ(names("forearm", "leg"), std::vector<std::string>({"shoulder_pitch", "shoulder_roll", "elbow"}));
  EXPECT_EQ(names("upper_arm", "forearm"), std::vector<std::string>({"elbow"}));
  EXPECT_TRUE(names("torso", "foot").empty());
}

TEST(FitRobot, TheShoulderPairsAreNeighboursAndEveryOtherPairIsChecked)
{
  ArmFixture f;
  std::vector<sca::Segment> segments = f.capsules.segments;
  const sca::FittedPairs pairs = sca::choosePairs(f.model, segments, f.zones, 500, 42);
  EXPECT_EQ(pairs.search.samples, 500);
  EXPECT_EQ(pairs.search.seed, 42u);
  EXPECT_DOUBLE_EQ(pairs.group_tolerance, f.zones.yellow_zone);
  ASSERT_EQ(pairs.rigid.size(), 1u);
  EXPECT_EQ(sca::pairName(pairs.checked, pairs.rigid[0].pair), "[torso, foot]");
  EXPECT_GT(pairs.rigid[0].max_distance, 0.0);
  // The upper arm starts inside the torso, beyond the shoulder's two axes through one point: the
  // shoulder is one 2-axis joint between them, and the leg is on the torso's rigid body.
  // The shoulder link between the two axes is a part of the joint, a neighbour of the leg
  // and the foot on the torso's rigid body.
  std::set<std::string> neighbours;
  for (const sca::NeighbourPair& n : pairs.neighbours)
  {
    neighbours.insert(sca::pairName(pairs.checked, n.pair));
    EXPECT_NEAR(n.spread, 0.0, 1e-12);
    if (sca::pairName(pairs.checked, n.pair) == "[torso, upper_arm]")
    {
      EXPECT_EQ(n.joints, std::vector<std::string>({"shoulder_pitch", "shoulder_roll"}));
      EXPECT_EQ(sca::neighbourText(n),
                "neighbours: one joint group between them (shoulder_pitch, shoulder_roll; axes within 0 mm of one point; "
                "nearest -15 mm)");
    }
  }
  EXPECT_EQ(neighbours, std::set<std::string>({"[torso, upper_arm]", "[leg, shoulder]", "[leg, upper_arm]",
                                               "[foot, shoulder]", "[foot, upper_arm]"}));
  EXPECT_TRUE(pairs.inseparable.empty());
  // Every other pair is checked: across the shoulder and the elbow (torso-forearm, in contact in
  // some postures; forearm-leg).
  EXPECT_EQ(pairs.checked.pairs.size() + pairs.rigid.size() + pairs.neighbours.size(), f.capsules.pairs.size());
  EXPECT_EQ(pairs.searched, static_cast<int>(f.capsules.pairs.size() - pairs.neighbours.size()) - 1);
  auto checked = [&](const std::string& a, const std::string& b) {
    const int ia = pairs.checked.segmentIndex(a), ib = pairs.checked.segmentIndex(b);
    return std::any_of(pairs.checked.pairs.begin(), pairs.checked.pairs.end(), [&](const sca::SegmentPair& p) {
      return (p.a == ia && p.b == ib) || (p.a == ib && p.b == ia);
    });
  };
  EXPECT_TRUE(checked("torso", "forearm"));
  EXPECT_TRUE(checked("forearm", "leg"));
}

namespace
{
// A base sphere (r 0.05), a far-away sphere on a fixed joint (so the base and the arm are not
// adjacent) and the arm's sphere (r 0.05) on `joint` at `origin`, its centre at `offset` from
// the joint: the gap is |origin + R(q) offset| - 0.1.
std::string swingUrdf(const std::string& joint, const std::string& origin, const std::string& offset)
{
  return R"(<robot name="swing">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="mast"><collision><origin xyz="0 0 1"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz=")" +
         offset + R"("/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="mount" type="fixed"><parent link="base"/><child link="mast"/></joint>
  )" + joint + R"(<parent link="mast"/><child link="arm"/><origin xyz=")" +
         origin + R"("/><axis xyz="0 0 1"/></joint>
</robot>)";
}

struct SwingFixture
{
  sca::KinematicModel model;
  std::vector<sca::Segment> segments;
  sca::Zones zones{0.1, 0.05, 0.003};

  explicit SwingFixture(const std::string& urdf_text)
    : model(sca::KinematicModel::fromUrdfString(urdf_text)), segments(fittedSegments(urdf_text, model, fakeLoader))
  {}
};
}  // namespace

TEST(FitRobot, APairThatCannotLeaveTheYellowZoneIsInseparableWithItsLargestDistance)
{
  // Swinging +-pi/2 about the joint 0.13 m away: the gap runs from 10 mm (q = 0) to
  // sqrt(0.13^2 + 0.02^2) - 0.1 = 31.5 mm at the limits.
  SwingFixture f(swingUrdf(R"(<joint name="swing" type="revolute"><limit lower="-1.5707963" upper="1.5707963" effort="1" velocity="1"/>)",
                           "0.13 0 0", "-0.02 0 0"));
  const sca::FittedPairs pairs = sca::choosePairs(f.model, f.segments, f.zones, sca::SeparationOptions{});
  EXPECT_TRUE(pairs.checked.pairs.empty());
  ASSERT_EQ(pairs.inseparable.size(), 1u);
  const sca::PairSeparation& s = pairs.inseparable[0];
  EXPECT_NEAR(s.max_distance, std::hypot(0.13, 0.02) - 0.1, 1e-6);
  EXPECT_NEAR(std::abs(s.q[0]), 1.5707963, 1e-6);
  EXPECT_EQ(sca::separationText(s), "inseparable: at most 31.5 mm apart over its 1 path DOF (swing)");
}

TEST(FitRobot, APairInContactThroughoutIsInseparableAlwaysInContact)
{
  // The arm's sphere turns about its own centre 0.05 m from the base's: 50 mm of overlap in every posture.
  SwingFixture f(swingUrdf(R"(<joint name="swing" type="revolute"><limit lower="-1" upper="1" effort="1" velocity="1"/>)",
                           "0.05 0 0", "0 0 0"));
  const sca::FittedPairs pairs = sca::choosePairs(f.model, f.segments, f.zones, sca::SeparationOptions{});
  ASSERT_EQ(pairs.inseparable.size(), 1u);
  EXPECT_TRUE(pairs.neighbours.empty());  // a single joint: no joint group
  EXPECT_LE(pairs.inseparable[0].max_distance, 0.0);
  EXPECT_NE(sca::separationText(pairs.inseparable[0]).find("always in contact"), std::string::npos);
}

TEST(FitRobot, TheAscentFindsTheLargestDistanceBetweenGridPoints)
{
  // A continuous joint, the arm's centre 0.02 m from it at 0.3 rad off the x axis: farthest
  // (0.12 + 0.02 - 0.1 = 40 mm) at q = pi - 0.3, not a grid point.
  SwingFixture f(swingUrdf(R"(<joint name="spin" type="continuous"><limit effort="1" velocity="1"/>)", "0.12 0 0",
                           std::to_string(0.02 * std::cos(0.3)) + " " + std::to_string(0.02 * std::sin(0.3)) + " 0"));
  const sca::CapsuleModel capsules = sca::makeCapsuleModel(f.model, f.segments);
  const sca::SegmentPair pair{capsules.segmentIndex("base"), capsules.segmentIndex("arm")};
  ASSERT_LT(pair.a, pair.b);
  const sca::PairSeparation s = sca::separatePair(f.model, capsules, pair, f.zones.yellow_zone);
  EXPECT_NEAR(s.max_distance, 0.04, 1e-6);
  EXPECT_FALSE(s.sampled);
  // Stopped at the first distance >= stop_at.
  const sca::PairSeparation early = sca::separatePair(f.model, capsules, pair, 0.02);
  EXPECT_GE(early.max_distance, 0.02);
  EXPECT_LT(early.evaluations, s.evaluations);
  // More path DOFs than the grid takes: random points, the same result for the same seed.
  sca::SeparationOptions sampled;
  sampled.max_grid_dofs = 0;
  sampled.samples = 50;
  const sca::PairSeparation r1 = sca::separatePair(f.model, capsules, pair, 1.0, sampled);
  const sca::PairSeparation r2 = sca::separatePair(f.model, capsules, pair, 1.0, sampled);
  EXPECT_TRUE(r1.sampled);
  EXPECT_NEAR(r1.max_distance, 0.04, 1e-6);
  EXPECT_EQ(r1.max_distance, r2.max_distance);
  EXPECT_EQ(r1.evaluations, r2.evaluations);
}

TEST(FitRobot, AMimicJointMovesThePairItIsOnThePathOf)
{
  // Two fingers, the second mimicking the first: they move relative to each other through the
  // one DOF that drives both.
  const std::string urdf = R"(<robot name="hand">
  <link name="palm"/>
  <link name="a"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="fa" type="revolute"><parent link="palm"/><child link="a"/><origin xyz="0.02 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="fb" type="revolute"><parent link="palm"/><child link="b"/><origin xyz="-0.02 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="0" effort="1" velocity="1"/><mimic joint="fa" multiplier="-1"/></joint>
</robot>)";
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf);
  ASSERT_EQ(model.dofCount(), 1);
  EXPECT_EQ(sca::pathDofs(model, model.linkIndex("a"), model.linkIndex("b")), std::vector<int>({0}));
  sca::Segment a, b;
  a.link = "a";
  b.link = "b";
  a.coarse = b.coarse = sca::Primitive{true, Vector3d(0, 0, 0.05), Vector3d(0, 0, 0.05), 0.01};
  const sca::CapsuleModel capsules = sca::makeCapsuleModel(model, {a, b});
  EXPECT_TRUE(sca::rigidPairs(model, capsules).empty());
  // Spread to 1 rad each: the centres 0.04 + 2 * 0.05 sin(1) apart.
  const sca::PairSeparation s = sca::separatePair(model, capsules, sca::SegmentPair{0, 1}, 1.0);
  EXPECT_NEAR(s.max_distance, 0.04 + 0.1 * std::sin(1.0) - 0.02, 1e-6);
}

TEST(FitRobot, ARestPostureThatIsNotClearNamesThePairThatStopsIt)
{
  // The gap reaches 50.1 mm at the limits (+-1 rad), short of the yellow zone + 10 mm.
  SwingFixture f(swingUrdf(R"(<joint name="swing" type="revolute"><limit lower="-1" upper="1" effort="1" velocity="1"/>)",
                           "0.16 0 0", "-0.02 0 0"));
  const sca::FittedPairs pairs = sca::choosePairs(f.model, f.segments, f.zones, sca::SeparationOptions{});
  ASSERT_EQ(pairs.checked.pairs.size(), 1u);  // it leaves the yellow zone: checked
  const sca::RestPostureResult rest = sca::findRestPosture(f.model, pairs.checked, f.zones, sca::RestPostureOptions{});
  EXPECT_FALSE(rest.clear);
  ASSERT_EQ(rest.blockers.size(), 1u);
  const sca::RestBlocker& b = rest.blockers[0];
  EXPECT_EQ(b.name, "[base, arm]");
  const double farthest = std::hypot(0.16 - 0.02 * std::cos(1.0), 0.02 * std::sin(1.0)) - 0.1;
  EXPECT_NEAR(b.distance, rest.min_distance, 1e-9);
  EXPECT_NEAR(b.reachable, farthest, 1e-6);
  EXPECT_EQ(b.dofs, std::vector<std::string>({"swing"}));
  EXPECT_EQ(b.at_limit, std::vector<std::string>({"swing"}));
  EXPECT_NE(b.advice.find("exclude it if the links cannot meet, or widen the joint limits of swing"), std::string::npos)
      << b.advice;
  std::printf("[ INFO     ] blocking: %s\n", sca::restBlockerText(b).c_str());
}

TEST(FitRobot, RestPostureIsInsideTheLimitsAndClearOfTheYellowZone)
{
  ArmFixture f;
  // Exclude the pair always in contact (inseparable: the tool excludes it), then find the rest posture.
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

TEST(FitRobot, HumanoidFittedModelIsCloseToTheHandWrittenOne)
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
