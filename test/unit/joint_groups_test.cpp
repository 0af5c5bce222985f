// Joint groups of the fit (include/self_collision_avoidance/fitting/capsule_fit.h, jointGroups,
// neighbourGroup): revolute joints whose axes pass near one point are one 2- or 3-axis joint, and
// the pairs across one such joint are neighbours, excluded like adjacent ones.
#include "capsule_fit_helpers.h"

#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/robot_yaml.h>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using capsule_fit_test::fittedSegments;

namespace
{
// A G1-like upper body: a 2-axis waist, a trunk with a head on a fixed joint and two arms (the
// trunk branches), each a 3-axis shoulder whose axes miss one point by a few mm (pitch and roll
// 12 mm apart, yaw 8 mm from roll) with the yaw joint 0.1 m down the arm, an elbow 0.2 m down,
// a wrist of pitch and yaw 40 mm apart, a hand. Every link but the torso and the waist's middle
// link has geometry.
std::string armLinks(const std::string& side, double y)
{
  auto cyl = [](const std::string& name, const std::string& xyz, double r, double l) {
    return "<link name=\"" + name + "\"><collision><origin xyz=\"" + xyz + "\"/><geometry><cylinder radius=\"" +
           std::to_string(r) + "\" length=\"" + std::to_string(l) + "\"/></geometry></collision></link>\n";
  };
  auto joint = [](const std::string& name, const std::string& parent, const std::string& child, const std::string& xyz,
                  const std::string& axis) {
    return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"1\" velocity=\"1\"/></joint>\n";
  };
  const std::string s = side;
  return cyl(s + "_sh_pitch", "0 0 0", 0.03, 0.04) + cyl(s + "_sh_roll", "0 0 -0.05", 0.03, 0.04) +
         cyl(s + "_upper", "0 0 -0.05", 0.035, 0.1) + cyl(s + "_fore", "0 0 -0.08", 0.03, 0.12) +
         cyl(s + "_wr_pitch", "0 0 -0.02", 0.025, 0.03) + cyl(s + "_hand", "0 0 -0.05", 0.03, 0.08) +
         joint(s + "_shoulder_pitch", "torso", s + "_sh_pitch", "0 " + std::to_string(y) + " 0.3", "0 1 0") +
         joint(s + "_shoulder_roll", s + "_sh_pitch", s + "_sh_roll", "0 0 -0.012", "1 0 0") +
         joint(s + "_shoulder_yaw", s + "_sh_roll", s + "_upper", "0 0.008 -0.1", "0 0 1") +
         joint(s + "_elbow", s + "_upper", s + "_fore", "0 0 -0.1", "0 1 0") +
         joint(s + "_wrist_pitch", s + "_fore", s + "_wr_pitch", "0 0 -0.16", "0 1 0") +
         joint(s + "_wrist_yaw", s + "_wr_pitch", s + "_hand", "0.04 0 -0.0", "0 0 1");
}

const std::string kUpperBodyUrdf = R"(<?xml version="1.0"?>
<robot name="upper_body">
  <link name="pelvis"><collision><geometry><sphere radius="0.08"/></geometry></collision></link>
  <link name="waist_mid"/>
  <link name="torso"><collision><origin xyz="0 0 0.2"/>
    <geometry><cylinder radius="0.09" length="0.2"/></geometry></collision></link>
  <link name="head"><collision><origin xyz="0 0 0.45"/><geometry><sphere radius="0.08"/></geometry></collision></link>
  <joint name="waist_yaw" type="revolute"><parent link="pelvis"/><child link="waist_mid"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="waist_pitch" type="revolute"><parent link="waist_mid"/><child link="torso"/><origin xyz="0 0 0.005"/>
    <axis xyz="0 1 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="neck" type="fixed"><parent link="torso"/><child link="head"/></joint>
)" + armLinks("l", 0.15) + armLinks("r", -0.15) + "</robot>";

}  // namespace

TEST(JointGroups, AreTheAxesThroughOnePointAndTheirPairsAreNeighbours)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(kUpperBodyUrdf);
  std::vector<std::vector<std::string>> groups;
  for (const sca::JointGroup& g : sca::jointGroups(model, 0.05))
  {
    std::vector<std::string> names;
    for (int j : g.joints)
      names.push_back(model.joints()[j].name);
    groups.push_back(names);
    EXPECT_LE(g.spread, 0.05);
  }
  // The trunk branches: the waist's group ends at it, each shoulder starts one.
  const std::vector<std::vector<std::string>> expected = {{"waist_yaw", "waist_pitch"},
                                                          {"l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw"},
                                                          {"l_elbow"},
                                                          {"l_wrist_pitch", "l_wrist_yaw"},
                                                          {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw"},
                                                          {"r_elbow"},
                                                          {"r_wrist_pitch", "r_wrist_yaw"}};
  std::vector<std::vector<std::string>> sorted = groups, want = expected;
  std::sort(sorted.begin(), sorted.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(sorted, want);
  // A tolerance below the wrist's 20 mm splits it.
  EXPECT_EQ(sca::jointGroups(model, 0.015).size(), expected.size() + 2);

  auto no_meshes = [](const std::string& f) -> sca::TriangleMesh { throw std::runtime_error("no mesh: " + f); };
  std::vector<sca::Segment> segments = fittedSegments(kUpperBodyUrdf, model, no_meshes);
  const sca::FittedPairs pairs = sca::choosePairs(model, segments, sca::Zones{0.1, 0.05, 0.003}, 200, 1);
  std::set<std::string> neighbours;  // "a b" and "b a"
  for (const sca::NeighbourPair& n : pairs.neighbours)
  {
    const std::string& a = pairs.checked.segments[n.pair.a].link;
    const std::string& b = pairs.checked.segments[n.pair.b].link;
    neighbours.insert("[" + a + ", " + b + "]");
    neighbours.insert("[" + b + ", " + a + "]");
  }
  for (const std::string& s : {"l", "r"})
  {
    // The shoulder's middle links and the upper arm against the trunk's rigid body (the head
    // included) and each other; the hand against the forearm across the wrist.
    for (const std::string& pair :
         {"[torso, " + s + "_sh_roll]", "[torso, " + s + "_upper]", "[head, " + s + "_sh_roll]",
          "[head, " + s + "_upper]",
          "[" + s + "_sh_pitch, " + s + "_upper]", "[" + s + "_fore, " + s + "_hand]"})
      EXPECT_TRUE(neighbours.count(pair)) << pair;
    // Across two groups: not neighbours, whatever the separation search says of them.
    for (const std::string& pair : {"[" + s + "_upper, " + s + "_hand]", "[" + s + "_sh_roll, " + s + "_fore]",
                                    "[head, " + s + "_fore]", "[pelvis, " + s + "_sh_roll]"})
      EXPECT_FALSE(neighbours.count(pair)) << pair;
  }
  // The first shoulder link is a part of the shoulder: a neighbour of the trunk's body.
  EXPECT_TRUE(neighbours.count("[head, l_sh_pitch]"));
  // The head on the trunk against the pelvis across the 2-axis waist (pelvis-torso: adjacent).
  EXPECT_TRUE(neighbours.count("[pelvis, head]"));
  EXPECT_FALSE(neighbours.count("[pelvis, torso]"));
  EXPECT_EQ(pairs.checked.pairs.size() + pairs.rigid.size() + pairs.neighbours.size() + pairs.inseparable.size(),
            sca::makeCapsuleModel(model, segments).pairs.size());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
