/// @file
/// The component sections of a template robot YAML (motion_control, collision_avoidance,
/// simulation, ...) carried over to a fitted robot: per-DOF entries of the template name its own
/// DOFs, so these are mapped to the DOFs of the same role on the new robot (walking x/y/yaw, the
/// trunk DOFs by type and axis), and those without a counterpart are dropped.
#pragma once

#include <self_collision_avoidance/kinematics.h>

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The planar walking DOFs of a robot (what the motion control's `walking.dofs` names); -1: none.
struct WalkingDofs
{
  int x = -1, y = -1, yaw = -1;
  bool complete() const { return x >= 0 && y >= 0 && yaw >= 0; }
};

/// The DOFs nearest the root that move every link of `segment_links`, prismatic along the root's
/// x and y and revolute about its z.
WalkingDofs findWalkingDofs(const KinematicModel& model, const std::vector<int>& segment_links);
/// The DOFs a robot YAML's motion_control.walking.dofs names (-1 where it names none or an
/// unknown one).
WalkingDofs namedWalkingDofs(const KinematicModel& model, const YAML::Node& root);

/// What a DOF is for, in terms two robots share: "walking x|y|yaw", or for the DOFs that move the
/// trunk (the virtual upper-body DOFs of the humanoid, the waist of another robot) "trunk
/// <prismatic|revolute> <x|y|z>" by the root-frame axis at the zero posture. Arm, head and leg
/// DOFs get no role (their names are the robot's own business).
std::vector<std::string> dofRoles(const KinematicModel& model, const WalkingDofs& walking);

/// How the template's DOF names become the robot's: a DOF name both have stays; another template
/// DOF is renamed to the robot's first DOF of the same role not named yet, or dropped.
struct DofMapping
{
  std::map<std::string, std::string> rename;
  std::set<std::string> drop;
  std::vector<std::string> notes;  ///< one line per renamed DOF
};
DofMapping mapTemplateDofs(const KinematicModel& template_model, const WalkingDofs& template_walking,
                           const KinematicModel& model, const WalkingDofs& walking);

/// The sections of the robot model (robot_config.h), which the fitter writes itself.
bool isRobotSection(const std::string& name);

/// A top-level section of the template robot YAML: its name and its (adapted) value.
struct GainSection
{
  std::string name;
  YAML::Node value;
};
/// The template's top-level sections but the robot model's, in the template's order, mapped: a
/// scalar that is a renamed DOF (map key, value or sequence item) gets the new name; a map entry
/// keyed by a dropped DOF and a sequence item naming one are removed, with a line in `notes`
/// saying so (`robot`: the robot's name, for that line).
std::vector<GainSection> adaptGainSections(const YAML::Node& template_root, const DofMapping& mapping,
                                           const std::string& robot, std::vector<std::string>& notes);

/// Emits a node as it was read: collections in their flow or block style, quoted scalars quoted
/// (yaml-cpp's own emission of a read node drops the quotes, which would turn a quoted "1" into
/// the number 1 for other readers).
void emitAsRead(YAML::Emitter& out, const YAML::Node& node);

}  // namespace self_collision_avoidance
