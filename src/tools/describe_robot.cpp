// Prints the DOFs (name, type, limits) and the links of a robot, and the segments of its capsule
// model: `describe_robot` reads robot_description and sca_config from the parameter server (as
// bringup.launch sets them); `describe_robot URDF [CONFIG]` reads files.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/ros/robot_loader.h>

#include <ros/ros.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <exception>
#include <memory>
#include <string>

namespace sca = self_collision_avoidance;

namespace
{
const char* typeName(sca::JointType type)
{
  switch (type)
  {
    case sca::JointType::Revolute:
      return "revolute";
    case sca::JointType::Continuous:
      return "continuous";
    case sca::JointType::Prismatic:
      return "prismatic";
    case sca::JointType::Fixed:
      return "fixed";
  }
  return "?";
}

void print(const sca::KinematicModel& model, const sca::RobotConfig* config)
{
  std::printf("DOF (%d):\n", model.dofCount());
  std::printf("  %-3s %-20s %-11s %10s %10s %10s\n", "#", "name", "type", "lower", "upper", "velocity");
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const sca::Dof& d = model.dofs()[i];
    std::printf("  %-3d %-20s %-11s %10.3f %10.3f %10.3f\n", i, d.name.c_str(), typeName(d.type), d.lower,
                d.upper, d.max_velocity);
  }
  std::printf("links (%d), root '%s':\n", model.linkCount(), model.linkName(model.rootLink()).c_str());
  for (int i = 0; i < model.linkCount(); ++i)
  {
    const int parent = model.parentLink(i);
    std::printf("  %-24s parent %s\n", model.linkName(i).c_str(),
                parent < 0 ? "-" : model.linkName(parent).c_str());
  }
  if (!config)
    return;
  std::printf("zones: warning %.3f m, yellow %.3f m, red %.3f m\n", config->zones.warning_zone,
              config->zones.yellow_zone, config->zones.red_zone);
  std::printf("segments (%zu), checked pairs %zu, excluded pairs %zu:\n", config->capsules.segments.size(),
              config->capsules.pairs.size(), config->capsules.excluded.size());
  for (const sca::Segment& s : config->capsules.segments)
    std::printf("  %-20s coarse %-7s fine %zu\n", s.link.c_str(), s.coarse.is_sphere ? "sphere" : "capsule",
                s.fine.size());
  for (const sca::Effector& e : config->effectors)
    std::printf("effector %s on frame %s\n", e.name.c_str(), e.frame.c_str());
}
}  // namespace

int main(int argc, char** argv)
{
  if (sca::printHelpIfAsked(argc, argv,
                             "usage: describe_robot [URDF [ROBOT_YAML]]\n"
                             "Prints the DOFs (name, type, limits), the links, the segments and the effectors of a robot:\n"
                             "of the files given, or without arguments of the running one (the parameters\n"
                             "robot_description and sca_config that bringup.launch sets).\n"))
    return 0;
  try
  {
    if (argc >= 2 && argv[1][0] != '_')
    {
      if (argc >= 3)
      {
        const YAML::Node yaml = sca::loadYamlFile(argv[2]);
        std::ifstream file(argv[1]);
        std::stringstream urdf;
        urdf << file.rdbuf();
        if (!file)
          throw std::runtime_error(std::string("cannot read the URDF file '") + argv[1] + "'");
        const sca::KinematicModel model = sca::modelFromUrdf(urdf.str(), yaml);
        const sca::RobotConfig config = sca::parseRobotConfig(yaml, model);
        print(model, &config);
      }
      else
        print(sca::KinematicModel::fromUrdfFile(argv[1]), nullptr);
      return 0;
    }
    ros::init(argc, argv, "describe_robot", ros::init_options::AnonymousName);
    ros::NodeHandle nh;
    const sca::LoadedRobot robot = sca::loadRobot(nh);
    print(*robot.model, &robot.config);
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "describe_robot: %s\n", e.what());
    return 1;
  }
}
