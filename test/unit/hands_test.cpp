// Hands and fingers in the fit (capsule_fit.h: findArmEffectors, fingerLinks, commandedDofs,
// LegTest): an arm effector stops where the arm's chain splits into fingers, the fingers are
// measured only, and legs are found by the kinematics, not by name.
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/kinematics.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
std::string joint(const std::string& name, const std::string& parent, const std::string& child, const std::string& xyz,
                  const std::string& axis)
{
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"" + axis +
         "\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"1\" velocity=\"1\"/></joint>\n";
}

std::string link(const std::string& name) { return "<link name=\"" + name + "\"/>\n"; }

// A floating pelvis with two 3-DOF legs (the longest chains) and a torso with two 4-DOF arms,
// each ending in a palm with a 2-DOF finger and a 1-DOF thumb.
std::string humanoidWithHands()
{
  std::string s = "<?xml version=\"1.0\"?><robot name=\"hands\">\n" + link("pelvis") + link("torso") +
                  joint("waist", "pelvis", "torso", "0 0 0.1", "0 0 1");
  for (const std::string side : {"l", "r"})
  {
    const std::string y = side == "l" ? "0.1" : "-0.1";
    s += link(side + "_hip") + link(side + "_thigh") + link(side + "_shin") + link(side + "_foot");
    s += joint(side + "_hip_yaw", "pelvis", side + "_hip", "0 " + y + " -0.05", "0 0 1");
    s += joint(side + "_hip_pitch", side + "_hip", side + "_thigh", "0 0 -0.05", "0 1 0");
    s += joint(side + "_knee", side + "_thigh", side + "_shin", "0 0 -0.4", "0 1 0");
    s += joint(side + "_ankle", side + "_shin", side + "_foot", "0 0 -0.4", "0 1 0");
    const std::string ya = side == "l" ? "0.2" : "-0.2";
    s += link(side + "_sh1") + link(side + "_sh2") + link(side + "_upper") + link(side + "_fore") + link(side + "_palm");
    s += joint(side + "_shoulder_pitch", "torso", side + "_sh1", "0 " + ya + " 0.35", "0 1 0");
    s += joint(side + "_shoulder_roll", side + "_sh1", side + "_sh2", "0 0 0", "1 0 0");
    s += joint(side + "_shoulder_yaw", side + "_sh2", side + "_upper", "0 0 -0.1", "0 0 1");
    s += joint(side + "_elbow", side + "_upper", side + "_fore", "0 0 -0.15", "0 1 0");
    s += joint(side + "_wrist", side + "_fore", side + "_palm", "0 0 -0.2", "0 0 1");
    s += link(side + "_finger1") + link(side + "_finger2") + link(side + "_thumb");
    s += joint(side + "_finger_0", side + "_palm", side + "_finger1", "0 0 -0.08", "0 1 0");
    s += joint(side + "_finger_1", side + "_finger1", side + "_finger2", "0 0 -0.03", "0 1 0");
    s += joint(side + "_thumb_0", side + "_palm", side + "_thumb", "0.02 0 -0.03", "1 0 0");
  }
  return s + "</robot>\n";
}
}  // namespace

TEST(Hands, ArmEffectorsStopAtThePalmNotAtAFingertipNorAFoot)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(humanoidWithHands());
  ASSERT_EQ(model.linkName(sca::findTrunkLink(model)), "torso");
  const std::vector<sca::Effector> arms = sca::findArmEffectors(model, model.makeState().q);
  ASSERT_EQ(arms.size(), 2u);
  EXPECT_EQ(arms[0].name, "left_arm");
  EXPECT_EQ(arms[0].frame, "l_palm");
  EXPECT_EQ(arms[1].frame, "r_palm");
}

TEST(Hands, TheFingersAreEveryLinkBelowThePalm)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(humanoidWithHands());
  std::vector<std::string> names;
  for (int l : sca::fingerLinks(model, model.linkIndex("l_palm")))
    names.push_back(model.linkName(l));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"l_finger1", "l_finger2", "l_thumb"}));
  // A link with one branch below it is no hand.
  EXPECT_TRUE(sca::fingerLinks(model, model.linkIndex("l_fore")).empty());
  EXPECT_TRUE(sca::fingerLinks(model, model.linkIndex("l_finger1")).empty());
}

TEST(Hands, LegsAndFingersAreMeasuredOnlyAndTheRestIsCommanded)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(humanoidWithHands());
  const std::vector<sca::Effector> arms = sca::findArmEffectors(model, model.makeState().q);
  const std::vector<bool> commanded = sca::commandedDofs(model, arms);
  auto is = [&](const char* dof) { return static_cast<bool>(commanded[static_cast<std::size_t>(model.dofIndex(dof))]); };
  for (const char* dof : {"waist", "l_shoulder_pitch", "l_elbow", "r_wrist"})
    EXPECT_TRUE(is(dof)) << dof;
  for (const char* dof : {"l_hip_yaw", "l_knee", "r_ankle", "l_finger_0", "l_finger_1", "r_thumb_0"})
    EXPECT_FALSE(is(dof)) << dof;
  const sca::LegTest legs(model, Eigen::VectorXd());
  EXPECT_TRUE(legs.isLeg(model.linkIndex("l_hip")));
  EXPECT_FALSE(legs.isLeg(model.linkIndex("l_sh1")));
  EXPECT_FALSE(legs.isLeg(model.linkIndex("torso")));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
