#include <self_collision_avoidance/experiment/experiment_cases.h>

#include <self_collision_avoidance/config_util.h>

#include <cstdio>
#include <random>

namespace self_collision_avoidance
{
std::vector<ExperimentCase> loadExperimentCases(const std::string& file, const ExperimentRobot& robot)
{
  const YAML::Node root = loadYamlFile(file);
  const YAML::Node list = requireNode(root, "cases", file);
  std::vector<ExperimentCase> cases;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string path = file + ": cases[" + std::to_string(i) + "]";
    ExperimentCase c;
    c.name = requireString(list[i], "name", path);
    c.description = list[i]["description"] ? list[i]["description"].as<std::string>() : "";
    c.effector = robot.effectorIndex(requireString(list[i], "effector", path), path);
    if (list[i]["via"])
      c.via = requireVector3(list[i], "via", path);
    c.target = requireVector3(list[i], "target", path);
    if (list[i]["expect"])
      for (std::size_t k = 0; k < list[i]["expect"].size(); ++k)
        c.expect.push_back(targetOutcomeFromName(list[i]["expect"][k].as<std::string>(), path + ".expect"));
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
