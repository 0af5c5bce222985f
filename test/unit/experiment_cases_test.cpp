// The experiment's scripted cases (experiment_cases.h): the shipped config/demo_cases.yaml, a
// case's external obstacles parsed in SolidPrimitive's order, errors that name the entry, and the
// obstacles posed in the root frame as the targets are.
#include <self_collision_avoidance/experiment/experiment_cases.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/robot_config.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

using namespace self_collision_avoidance;

namespace
{
const std::string kSource = SCA_SOURCE_DIR;

// The shipped humanoid as the experiment sees it.
struct Humanoid
{
  std::shared_ptr<const KinematicModel> model =
      std::make_shared<const KinematicModel>(KinematicModel::fromUrdfFile(kSource + "/urdf/humanoid.urdf"));
  YAML::Node yaml = loadYamlFile(kSource + "/config/humanoid.yaml");
  RobotConfig config = parseRobotConfig(yaml, *model);
  ExperimentRobot robot{model, config, yaml, ReachSearchConfig{200, 1e-4}};
};

// A cases file of `text` in the test's temporary folder; its path.
std::string writeCases(const std::string& text)
{
  static int count = 0;
  const std::string path = testing::TempDir() + "experiment_cases_test_" + std::to_string(++count) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// A file of one plain case (cases[0]) and one with `obstacles` (the YAML of the list, cases[1]).
std::string withObstacles(const std::string& obstacles)
{
  return "cases:\n"
         "  - {name: plain, effector: left_arm, target: [0.2, 0.2, 0.8]}\n"
         "  - name: with_obstacles\n"
         "    effector: right_arm\n"
         "    target: [0.3, -0.2, 0.9]\n"
         "    obstacles:\n" +
         obstacles;
}

// The distance (m) from `point` to the segment a-b.
double distanceToSegment(const Eigen::Vector3d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double t = std::min(1.0, std::max(0.0, (point - a).dot(ab) / ab.squaredNorm()));
  return (a + t * ab - point).norm();
}
}  // namespace

// Every shipped case loads; obstacle_on_path is the Fig. 6 crossing with a sphere on its straight
// path, the others have no obstacle.
TEST(ExperimentCases, ShippedDemoCasesLoad)
{
  Humanoid h;
  const std::vector<ExperimentCase> cases = loadExperimentCases(kSource + "/config/demo_cases.yaml", h.robot);
  ASSERT_GE(cases.size(), 5u);
  const ExperimentCase* crossing = nullptr;
  const ExperimentCase* on_path = nullptr;
  for (const ExperimentCase& c : cases)
  {
    EXPECT_FALSE(c.expect.empty()) << c.name;
    if (c.name == "fig6_crossing")
      crossing = &c;
    else if (c.name == "obstacle_on_path")
      on_path = &c;
    else
      EXPECT_TRUE(c.obstacles.empty()) << c.name;
  }
  ASSERT_NE(crossing, nullptr);
  ASSERT_NE(on_path, nullptr);
  EXPECT_TRUE(crossing->obstacles.empty());
  EXPECT_EQ(on_path->effector, crossing->effector);
  ASSERT_TRUE(on_path->via);
  ASSERT_EQ(on_path->obstacles.size(), 1u);
  const PrimitiveObstacle& sphere = on_path->obstacles[0];
  EXPECT_EQ(sphere.shape, ObstacleShape::Sphere);
  EXPECT_TRUE(checkObstacleSize(sphere).empty());
  // On the way: the straight path from the via point to the target passes through the sphere,
  // and neither end is inside it.
  const Eigen::Vector3d centre = sphere.pose.translation();
  EXPECT_LT(distanceToSegment(centre, *on_path->via, on_path->target), sphere.size.x());
  EXPECT_GT((*on_path->via - centre).norm(), sphere.size.x());
  EXPECT_GT((on_path->target - centre).norm(), sphere.size.x());
  ASSERT_EQ(on_path->expect.size(), 1u);
  EXPECT_EQ(on_path->expect[0], TargetOutcome::Reached);
}

// Each shape in SolidPrimitive's order (cylinder and cone: height, radius), the orientation a
// quaternion [x, y, z, w].
TEST(ExperimentCases, ObstaclesOfEveryShape)
{
  Humanoid h;
  const std::string file = writeCases(withObstacles(
      "      - {id: ball, type: sphere, dimensions: [0.06], position: [0.3, 0.0, 1.0]}\n"
      "      - {id: crate, type: box, dimensions: [0.1, 0.2, 0.3], position: [0.4, -0.1, 0.8],\n"
      "         orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}\n"
      "      - {id: post, type: cylinder, dimensions: [0.5, 0.04], position: [0.5, 0.3, 0.25]}\n"
      "      - {id: cone, type: cone, dimensions: [0.2, 0.05], position: [0.5, -0.3, 0.1]}\n"));
  const std::vector<ExperimentCase> cases = loadExperimentCases(file, h.robot);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_TRUE(cases[0].obstacles.empty());
  const std::vector<PrimitiveObstacle>& o = cases[1].obstacles;
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].id, "ball");
  EXPECT_EQ(o[0].shape, ObstacleShape::Sphere);
  EXPECT_DOUBLE_EQ(o[0].size.x(), 0.06);
  EXPECT_TRUE(o[0].pose.translation().isApprox(Eigen::Vector3d(0.3, 0.0, 1.0)));
  EXPECT_TRUE(o[0].pose.linear().isIdentity());
  EXPECT_EQ(o[1].shape, ObstacleShape::Box);
  EXPECT_TRUE(o[1].size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  // A quarter turn about z: the box's x axis along the base's y.
  EXPECT_TRUE((o[1].pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(o[2].shape, ObstacleShape::Cylinder);
  EXPECT_DOUBLE_EQ(o[2].size.x(), 0.04);  // radius
  EXPECT_DOUBLE_EQ(o[2].size.y(), 0.5);   // height
  EXPECT_EQ(o[3].shape, ObstacleShape::Cone);
  EXPECT_DOUBLE_EQ(o[3].size.x(), 0.05);
  EXPECT_DOUBLE_EQ(o[3].size.y(), 0.2);
  for (const PrimitiveObstacle& obstacle : o)
    EXPECT_TRUE(checkObstacleSize(obstacle).empty()) << obstacle.id;
}

// A bad entry is refused with the path of the entry at fault.
TEST(ExperimentCases, BadObstaclesAreNamed)
{
  Humanoid h;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"      - {id: a, type: torus, dimensions: [0.1], position: [0, 0, 1]}\n", "cases[1].obstacles[0].type"},
      {"      - {id: a, type: sphere, dimensions: [0.1, 0.2], position: [0, 0, 1]}\n",
       "cases[1].obstacles[0].dimensions: a sphere has 1"},
      {"      - {id: a, type: cylinder, dimensions: [0.3, -0.02], position: [0, 0, 1]}\n",
       "cases[1].obstacles[0].dimensions[1]: -0.02 m"},
      {"      - {id: a, type: box, dimensions: [0.1, x, 0.1], position: [0, 0, 1]}\n",
       "cases[1].obstacles[0].dimensions[1]"},
      {"      - {id: a, type: sphere, position: [0, 0, 1]}\n", "cases[1].obstacles[0].dimensions: missing"},
      {"      - {id: a, type: sphere, dimensions: [0.1]}\n", "cases[1].obstacles[0].position"},
      {"      - {id: a, type: sphere, dimensions: [0.1], position: [0, 1]}\n", "cases[1].obstacles[0].position"},
      {"      - {id: a, type: box, dimensions: [0.1, 0.1, 0.1], position: [0, 0, 1], orientation: [0, 0, 0, 2]}\n",
       "cases[1].obstacles[0].orientation: not a unit quaternion"},
      {"      - {id: a, type: box, dimensions: [0.1, 0.1, 0.1], position: [0, 0, 1], orientation: [0, 0, 1]}\n",
       "cases[1].obstacles[0].orientation"},
      {"      - {type: sphere, dimensions: [0.1], position: [0, 0, 1]}\n", "cases[1].obstacles[0].id"},
      {"      - {id: cloud, type: sphere, dimensions: [0.1], position: [0, 0, 1]}\n", "cases[1].obstacles[0].id"},
      {"      - {id: a, type: sphere, dimensions: [0.1], position: [0, 0, 1]}\n"
       "      - {id: a, type: sphere, dimensions: [0.2], position: [0, 0, 2]}\n",
       "cases[1].obstacles[1].id: 'a' repeated"},
      {"      - {id: a, type: sphere, dimensions: [0.1], position: [0, 0, 1], radius: 0.1}\n",
       "cases[1].obstacles[0].radius: unknown key"},
      {"      - just_a_name\n", "cases[1].obstacles[0]"},
      {"      {id: a}\n", "cases[1].obstacles: must be a list"},
  };
  for (const auto& [yaml, expected] : bad)
  {
    const std::string file = writeCases(withObstacles(yaml));
    try
    {
      loadExperimentCases(file, h.robot);
      ADD_FAILURE() << "accepted:\n" << yaml;
    }
    catch (const ConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what() << "\nexpected: " << expected;
      EXPECT_EQ(std::string(e.what()).rfind(file + ": ", 0), 0u) << e.what();
    }
  }
  // A misspelt case key would leave the case without its obstacles.
  const std::string misspelt = writeCases("cases:\n  - {name: a, effector: left_arm, target: [0.2, 0.2, 0.8],\n"
                                          "     obstacle: [{id: a, type: sphere, dimensions: [0.1], position: [0, 0, 1]}]}\n");
  try
  {
    loadExperimentCases(misspelt, h.robot);
    ADD_FAILURE() << "a misspelt key was accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("cases[0].obstacle: unknown key"), std::string::npos) << e.what();
  }
}

// The obstacles follow the base as the targets do: a base walked and turned moves them with it.
TEST(ExperimentCases, ObstaclesArePosedInTheRootFrameAsTheTargets)
{
  Humanoid h;
  ExperimentCase c;
  c.target = Eigen::Vector3d(0.3, 0.1, 0.9);
  PrimitiveObstacle box;
  box.id = "box";
  box.shape = ObstacleShape::Box;
  box.size = Eigen::Vector3d(0.1, 0.2, 0.3);
  box.pose.translation() = Eigen::Vector3d(0.4, -0.1, 0.8);
  box.pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  c.obstacles = {box};
  KinematicState state = h.model->makeState();
  h.model->forwardKinematics(h.config.rest_posture, state);
  const Eigen::Isometry3d at_rest = state.link_poses[static_cast<std::size_t>(h.robot.baseLink())];
  Eigen::Isometry3d walked = Eigen::Isometry3d::Identity();
  walked.translation() = Eigen::Vector3d(1.0, -0.5, 0.0);
  walked.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  walked = walked * at_rest;
  for (const Eigen::Isometry3d& base : {at_rest, walked})
  {
    const std::vector<PrimitiveObstacle> root = caseObstaclesInRoot(c, h.robot, base);
    ASSERT_EQ(root.size(), 1u);
    EXPECT_EQ(root[0].id, "box");
    EXPECT_TRUE(root[0].size.isApprox(box.size));
    EXPECT_TRUE(root[0].pose.translation().isApprox(h.robot.toRoot(base, box.pose.translation()), 1e-12));
    // The target and the obstacle keep their offset in the base's frame.
    const Eigen::Vector3d offset = h.robot.toRoot(base, c.target) - root[0].pose.translation();
    EXPECT_NEAR(offset.norm(), (c.target - box.pose.translation()).norm(), 1e-12);
    EXPECT_TRUE(root[0].pose.linear().isApprox((base * at_rest.inverse()).linear() * box.pose.linear(), 1e-12));
  }
  EXPECT_TRUE(caseObstaclesInRoot(ExperimentCase(), h.robot, walked).empty());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
