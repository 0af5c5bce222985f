/// @file
/// The robot part of config/<robot>.yaml: zones, the two-layer capsule model of the segments
/// (paper Section II), the segment pairs, the effectors and the rest posture.
///
/// YAML schema (all lengths in metres, angles in radians, points in the link frame):
///
///   zones: {warning: 0.100, yellow: 0.050, red: 0.003}
///   segments:
///     - link: l_forearm
///       coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.2], radius: 0.04}
///       fine:                    # optional, at most ten; empty or absent: the coarse one
///         - {type: capsule, a: [...], b: [...], radius: 0.035}
///     - link: head
///       coarse: {type: sphere, center: [0, 0, 0.1], radius: 0.12}
///   exclusions:                  # pairs never checked; adjacent segments are excluded anyway
///     - [torso, base_link]
///   effectors:
///     - {name: left_arm, frame: l_wrist}
///     - {name: right_arm, frame: r_elbow_link, point: [0.3, 0, 0]}   # a point on the link
///   floating_base:               # optional: the URDF's root floats (no joint to the world)
///     frame: odom                # the model adds odom -x-> -y-> -yaw-> the URDF root
///     joints: {x: walk_x, y: walk_y, yaw: walk_yaw}
///     height: 1.05               # m, the URDF root above odom when standing
///     range: 100                 # m, limits of x and y (optional)
///     max_speed: 0.3             # m/s (optional)
///     max_yaw_rate: 0.5          # rad/s (optional)
///   rest_posture: {l_elbow: -0.5, ...}   # every DOF named must exist; the rest default to 0
///                                        # clamped into the joint limits
///
/// Two segments are *adjacent* when the tree path between their links passes through no other
/// link that has a segment: such pairs touch by construction and are never checked.
#pragma once

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/input_checks.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

namespace self_collision_avoidance
{
/// A sphere-swept line (capsule) between a and b, or a sphere (a == b, is_sphere), in the frame
/// of its link.
struct Primitive
{
  bool is_sphere = false;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< end point (capsule) or centre (sphere), m
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< other end point; equals a for a sphere
  double radius = 0.0;                          ///< m, > 0
};

/// The collision model of one segment (a physical link): one coarse primitive and up to
/// kMaxFinePrimitives fine ones (paper Section II). `fine` is never empty after loading: a
/// segment given without a fine model uses its coarse primitive as its fine model.
struct Segment
{
  std::string link;
  int link_index = -1;
  Primitive coarse;
  std::vector<Primitive> fine;
};

constexpr int kMaxFinePrimitives = 10;  ///< paper Section II: "up to 10 primitives"

/// Two segments whose distance is computed (indices into CapsuleModel::segments).
struct SegmentPair
{
  int a;  ///< index into CapsuleModel::segments, a < b
  int b;
};

/// The segments of a robot as capsules and spheres in two layers (coarse, fine), and the pairs checked.
struct CapsuleModel
{
  std::vector<Segment> segments;
  std::vector<SegmentPair> pairs;  ///< every pair that is checked: all minus exclusions/adjacent
  std::vector<SegmentPair> excluded;  ///< listed in `exclusions` or adjacent (for reports)
  int segmentIndex(const std::string& link) const;  ///< -1 if the link has no segment
};

/// A position task: the origin of `frame` (a URDF link), or the point `point` on it, should
/// reach the target.
struct Effector
{
  std::string name;  ///< e.g. left_arm: topics are <name>/target
  std::string frame;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, in `frame`
  bool has_point = false;  ///< given as a point: link_index is its point frame, name + "_point"
  int link_index = -1;     ///< the link whose origin is the effector
};

/// What the robot YAML adds to the URDF's tree: the planar base of `floating_base` and a point
/// frame (name + "_point") per effector given with a `point`. Throws ConfigError naming the entry.
ModelExtensions parseModelExtensions(const YAML::Node& root);
/// The model of a robot: the URDF with the extensions of its robot YAML `root` (ModelError for
/// the URDF, ConfigError for the YAML).
KinematicModel modelFromUrdf(const std::string& urdf_xml, const YAML::Node& root);

/// The robot YAML as parsed: zones, capsule model, effectors, rest posture, input checks.
struct RobotConfig
{
  Zones zones;
  CapsuleModel capsules;
  std::vector<Effector> effectors;
  Eigen::VectorXd rest_posture;  ///< dofCount(), inside the joint limits
  InputChecks input_checks;      ///< section input_checks (optional)
};

/// Parses the robot part of the YAML document `root` against `model`. Throws ConfigError whose
/// message names the offending entry: unknown link, a radius <= 0, more than ten fine
/// primitives, a pair naming an unknown link, zones out of order (need 0 < red < yellow <=
/// warning), a missing field, an unknown primitive type, an unknown joint in rest_posture, a rest
/// posture outside the joint limits, a duplicate segment or effector.
RobotConfig parseRobotConfig(const YAML::Node& root, const KinematicModel& model);
Zones parseZones(const YAML::Node& zones_node, const std::string& path);
/// Throws ConfigError unless 0 < red < yellow <= warning; used by the loader and by run-time
/// reconfiguration.
void validateZones(const Zones& zones, const std::string& path);

/// Convenience for tests and tools: YAML::LoadFile + parseRobotConfig (a YAML syntax error is
/// reported as ConfigError naming the file and line).
YAML::Node loadYamlFile(const std::string& path);

}  // namespace self_collision_avoidance
