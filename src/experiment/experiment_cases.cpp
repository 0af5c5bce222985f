#include <self_collision_avoidance/experiment/experiment_cases.h>

#include <self_collision_avoidance/config_util.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

namespace self_collision_avoidance
{
namespace
{
// A case key that is misspelt (`obstacle:` for `obstacles:`) would otherwise be ignored.
const std::vector<std::string> kCaseKeys = {"name", "description", "effector", "via", "target", "expect", "obstacles"};
const std::vector<std::string> kObstacleKeys = {"id", "type", "dimensions", "position", "orientation"};
// Tolerance on a quaternion's norm: that of the obstacles topic (obstacle_messages.cpp).
constexpr double kUnitQuaternionTolerance = 1e-3;

// The numbers of the sequence `key` (any count), each finite.
std::vector<double> requireNumbers(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const YAML::Node list = node[key];
  const std::string entry = joinPath(path, key);
  if (!list)
    throw ConfigError(entry + ": missing");
  if (!list.IsSequence())
    throw ConfigError(entry + ": must be a list of numbers");
  std::vector<double> values;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    double value = 0.0;
    try
    {
      value = list[i].as<double>();
    }
    catch (const YAML::Exception&)
    {
      throw ConfigError(entry + "[" + std::to_string(i) + "]: not a number");
    }
    if (!std::isfinite(value))
      throw ConfigError(entry + "[" + std::to_string(i) + "]: not finite");
    values.push_back(value);
  }
  return values;
}
}  // namespace

PrimitiveObstacle parseCaseObstacle(const YAML::Node& node, const std::string& path)
{
  if (!node.IsMap())
    throw ConfigError(path + ": must be a map of id, type, dimensions, position, orientation");
  requireKnownKeys(node, path, kObstacleKeys);
  PrimitiveObstacle obstacle;
  obstacle.id = requireString(node, "id", path);
  if (obstacle.id.empty() || obstacle.id == kCloudObstacleName)
    throw ConfigError(joinPath(path, "id") + ": empty or '" + kCloudObstacleName + "' (the point cloud's name)");
  const std::string type = requireString(node, "type", path);
  std::size_t count = 0;
  if (type == "sphere")
  {
    obstacle.shape = ObstacleShape::Sphere;
    count = 1;
  }
  else if (type == "box")
  {
    obstacle.shape = ObstacleShape::Box;
    count = 3;
  }
  else if (type == "cylinder" || type == "cone")
  {
    obstacle.shape = type == "cylinder" ? ObstacleShape::Cylinder : ObstacleShape::Cone;
    count = 2;
  }
  else
    throw ConfigError(joinPath(path, "type") + ": unknown type '" + type + "' (expected sphere, box, cylinder or cone)");
  const std::vector<double> dimensions = requireNumbers(node, "dimensions", path);
  if (dimensions.size() != count)
    throw ConfigError(joinPath(path, "dimensions") + ": a " + type + " has " + std::to_string(count) +
                      " (shape_msgs/SolidPrimitive's order), got " + std::to_string(dimensions.size()));
  for (std::size_t i = 0; i < count; ++i)
    if (!(dimensions[i] > 0.0 && dimensions[i] <= kMaxObstacleSize))
      throw ConfigError(joinPath(path, "dimensions") + "[" + std::to_string(i) + "]: " + formatNumber(dimensions[i]) +
                        " m is not in (0, " + formatNumber(kMaxObstacleSize) + "]");
  // PrimitiveObstacle::size: cylinder and cone (radius, height), SolidPrimitive (height, radius).
  if (obstacle.shape == ObstacleShape::Sphere)
    obstacle.size = Eigen::Vector3d(dimensions[0], 0.0, 0.0);
  else if (obstacle.shape == ObstacleShape::Box)
    obstacle.size = Eigen::Vector3d(dimensions[0], dimensions[1], dimensions[2]);
  else
    obstacle.size = Eigen::Vector3d(dimensions[1], dimensions[0], 0.0);
  obstacle.pose = Eigen::Isometry3d::Identity();
  obstacle.pose.translation() = requireVector3(node, "position", path);
  if (node["orientation"])
  {
    const std::vector<double> q = requireNumbers(node, "orientation", path);
    if (q.size() != 4)
      throw ConfigError(joinPath(path, "orientation") + ": a quaternion [x, y, z, w] has 4 numbers, got " +
                        std::to_string(q.size()));
    const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
    if (std::abs(rotation.norm() - 1.0) > kUnitQuaternionTolerance)
      throw ConfigError(joinPath(path, "orientation") + ": not a unit quaternion (norm " +
                        formatNumber(rotation.norm()) + ")");
    obstacle.pose.linear() = rotation.normalized().toRotationMatrix();
  }
  return obstacle;
}

std::vector<PrimitiveObstacle> caseObstaclesInRoot(const ExperimentCase& c, const ExperimentRobot& robot,
                                                   const Eigen::Isometry3d& base_pose)
{
  std::vector<PrimitiveObstacle> obstacles = c.obstacles;
  for (PrimitiveObstacle& o : obstacles)
    o.pose = robot.toRoot(base_pose, o.pose);
  return obstacles;
}

std::vector<ExperimentCase> loadExperimentCases(const std::string& file, const ExperimentRobot& robot)
{
  const YAML::Node root = loadYamlFile(file);
  const YAML::Node list = requireNode(root, "cases", file);
  std::vector<ExperimentCase> cases;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string path = file + ": cases[" + std::to_string(i) + "]";
    ExperimentCase c;
    requireKnownKeys(list[i], path, kCaseKeys);
    c.name = requireString(list[i], "name", path);
    c.description = list[i]["description"] ? list[i]["description"].as<std::string>() : "";
    c.effector = robot.effectorIndex(requireString(list[i], "effector", path), path);
    if (list[i]["via"])
      c.via = requireVector3(list[i], "via", path);
    c.target = requireVector3(list[i], "target", path);
    if (list[i]["expect"])
      for (std::size_t k = 0; k < list[i]["expect"].size(); ++k)
        c.expect.push_back(targetOutcomeFromName(list[i]["expect"][k].as<std::string>(), path + ".expect"));
    if (const YAML::Node obstacles = list[i]["obstacles"])
    {
      if (!obstacles.IsSequence())
        throw ConfigError(path + ".obstacles: must be a list");
      std::set<std::string> ids;
      for (std::size_t k = 0; k < obstacles.size(); ++k)
      {
        const std::string entry = path + ".obstacles[" + std::to_string(k) + "]";
        c.obstacles.push_back(parseCaseObstacle(obstacles[k], entry));
        if (!ids.insert(c.obstacles.back().id).second)
          throw ConfigError(entry + ".id: '" + c.obstacles.back().id + "' repeated in this case");
      }
    }
    cases.push_back(c);
  }
  return cases;
}

std::vector<ExperimentCase> randomExperimentCases(const ExperimentRobot& robot, const ExperimentConfig& config, int n,
                                                  unsigned seed)
{
  const KinematicModel& model = robot.model();
  const std::vector<Effector>& effectors = robot.config().effectors;
  std::mt19937 rng(seed);
  std::vector<int> fixed = robot.walkingDofs();
  // The body DOFs (everything that moves the base link's children but not an arm alone) stay at
  // rest too: the box is the arm's reach from the resting body.
  for (int d = 0; d < model.dofCount(); ++d)
    if (model.dofMovesLink(d, effectors[0].link_index) && effectors.size() > 1 &&
        model.dofMovesLink(d, effectors[1].link_index))
      fixed.push_back(d);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const Effector& e : effectors)
  {
    boxes.push_back(effectorWorkspaceBox(model, e.link_index, robot.config().rest_posture, fixed,
                                         config.workspace_samples, config.workspace_margin, rng));
    const Eigen::AlignedBox3d& b = boxes.back();
    std::printf("[experiment] %s targets from the box [%.2f %.2f] x [%.2f %.2f] x [%.2f %.2f] m (base frame)\n",
                e.name.c_str(), b.min().x(), b.max().x(), b.min().y(), b.max().y(), b.min().z(), b.max().z());
  }
  std::uniform_int_distribution<int> which(0, static_cast<int>(boxes.size()) - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ExperimentCase> cases;
  for (int i = 0; i < n; ++i)
  {
    ExperimentCase c;
    c.effector = which(rng);
    const Eigen::AlignedBox3d& b = boxes[c.effector];
    for (int k = 0; k < 3; ++k)
      c.target[k] = b.min()[k] + unit(rng) * (b.max()[k] - b.min()[k]);
    c.name = "random_" + std::to_string(i + 1);
    cases.push_back(c);
  }
  return cases;
}

}  // namespace self_collision_avoidance
