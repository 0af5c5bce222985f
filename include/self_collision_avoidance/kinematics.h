/// @file
/// Kinematic tree of a robot read from URDF (urdfdom): forward kinematics of every link and the
/// Jacobians of points fixed on links, all in the frame of the URDF's root link.
///
/// ROS-free. The per-cycle calls (forwardKinematics, pointJacobian, spatialJacobian) do not
/// allocate: all storage lives in a KinematicState made once by makeState().
#pragma once

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace urdf
{
class ModelInterface;
}

namespace self_collision_avoidance
{
/// A URDF the kinematics cannot use (no root, a loop, a floating or planar joint, a parse error).
class ModelError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

enum class JointType
{
  Fixed,
  Revolute,
  Continuous,
  Prismatic
};

/// An independent degree of freedom: a movable, non-mimic URDF joint. Position in rad or m.
struct Dof
{
  std::string name;
  JointType type;
  double lower;         ///< rad or m; -inf for continuous joints
  double upper;         ///< rad or m; +inf for continuous joints
  double max_velocity;  ///< rad/s or m/s (URDF <limit velocity>)
};

/// Every URDF joint, movable or not, in a parent-before-child order.
struct Joint
{
  std::string name;
  JointType type;
  int parent_link;                ///< index into links
  int child_link;                 ///< index into links
  Eigen::Isometry3d origin;       ///< child joint frame in the parent link frame (URDF <origin>)
  Eigen::Vector3d axis;           ///< unit axis in the joint frame (URDF <axis>)
  int dof;                        ///< index of the Dof that drives it, -1 if fixed
  double multiplier;              ///< mimic: joint position = multiplier * q[dof] + offset
  double offset;
};

/// The paper's walking DOFs (Section IV) as a virtual planar base for a URDF whose root link
/// floats (no joint to the world): prismatic x, prismatic y and revolute yaw about z, added by
/// the model between a world-fixed frame and the URDF's root. Robot YAML section
/// `floating_base` (robot_config.h).
struct PlanarBase
{
  std::string frame = "odom";  ///< world-fixed root link of the model (REP 105)
  std::string x = "walk_x";    ///< name of the prismatic x DOF
  std::string y = "walk_y";    ///< name of the prismatic y DOF
  std::string yaw = "walk_yaw";  ///< name of the revolute yaw DOF
  double height = 0.0;         ///< m, the URDF root above `frame` (standing height)
  double range = 100.0;        ///< m, x and y stay within [-range, range]
  double max_speed = 0.3;      ///< m/s, velocity limit of x and y
  double max_yaw_rate = 0.5;   ///< rad/s, velocity limit of yaw (limits: [-pi, pi])
};

/// A point fixed on a link, added to the model as a link of its own on a fixed joint: an
/// effector that is not the origin of a URDF link (an arm that ends at its elbow link).
struct PointFrame
{
  std::string name;    ///< the added link; must not exist in the URDF
  std::string parent;  ///< the URDF link it is fixed on
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, in the parent link's frame
};

/// What the robot YAML adds to the URDF's tree (robot_config.h, modelExtensions()).
struct ModelExtensions
{
  std::optional<PlanarBase> planar_base;
  std::vector<PointFrame> point_frames;
};

using Isometry3dVector = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

/// Everything forwardKinematics() computes for one joint vector; made by KinematicModel::makeState().
struct KinematicState
{
  Eigen::VectorXd q;                        ///< the joint vector it was computed at (dofCount())
  Isometry3dVector link_poses;              ///< pose of each link in the root frame
  std::vector<Eigen::Vector3d> joint_axes;  ///< axis of each joint in the root frame
  std::vector<Eigen::Vector3d> joint_positions;  ///< origin of each joint frame in the root frame
};

/// The kinematic tree of a URDF: DOFs, links, forward kinematics and Jacobians (root frame, SI units).
class KinematicModel
{
public:
  /// Throws ModelError with a message naming the offending element. With a planar base, the
  /// URDF's root floats and the model adds the virtual planar base above it (its links are
  /// frame, x + "_link" and y + "_link"; none may exist in the URDF); point frames become links
  /// on fixed joints.
  static KinematicModel fromUrdfString(const std::string& urdf_xml, const ModelExtensions& extensions = {});
  static KinematicModel fromUrdfFile(const std::string& path, const ModelExtensions& extensions = {});
  explicit KinematicModel(const urdf::ModelInterface& model);

  /// The virtual planar base, if the model added one.
  const std::optional<PlanarBase>& planarBase() const { return planar_base_; }
  /// The URDF's own root link: rootLink() without a planar base, the child of the yaw DOF with one.
  int urdfRootLink() const { return urdf_root_link_; }

  int dofCount() const { return static_cast<int>(dofs_.size()); }
  const std::vector<Dof>& dofs() const { return dofs_; }
  /// Index of the Dof named `name`, -1 if there is none (mimic and fixed joints have none).
  int dofIndex(const std::string& name) const;
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  Eigen::VectorXd velocityLimits() const;

  int linkCount() const { return static_cast<int>(link_names_.size()); }
  const std::vector<std::string>& linkNames() const { return link_names_; }
  const std::string& linkName(int link) const { return link_names_[link]; }
  /// Index of the link named `name`, -1 if there is none.
  int linkIndex(const std::string& name) const;
  int rootLink() const { return 0; }
  /// Index of the parent link, -1 for the root.
  int parentLink(int link) const { return parent_link_[link]; }
  /// Index of the joint between link and its parent, -1 for the root.
  int parentJoint(int link) const { return parent_joint_[link]; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// True when moving `dof` moves `link` (the Dof drives a joint between the root and the link).
  bool dofMovesLink(int dof, int link) const;
  /// The links on the tree path from a to b, both ends excluded.
  std::vector<int> linksBetween(int a, int b) const;

  /// A state with all storage allocated, at the zero joint vector clamped into the limits.
  KinematicState makeState() const;
  /// q has dofCount() entries. No allocation.
  void forwardKinematics(const Eigen::VectorXd& q, KinematicState& state) const;
  /// Translational Jacobian (3 x dofCount) of the point fixed on `link` that is at `point` (root
  /// frame) in `state`: d point / d q. J must already be 3 x dofCount. No allocation.
  void pointJacobian(const KinematicState& state, int link, const Eigen::Vector3d& point,
                     Eigen::Ref<Eigen::MatrixXd> J) const;
  /// Spatial Jacobian (6 x dofCount) of the same point: rows 0-2 linear velocity, rows 3-5
  /// angular velocity of the link, both in the root frame. J must already be 6 x dofCount.
  void spatialJacobian(const KinematicState& state, int link, const Eigen::Vector3d& point,
                       Eigen::Ref<Eigen::MatrixXd> J) const;

private:
  KinematicModel() = default;

  std::vector<std::string> link_names_;
  std::vector<int> parent_link_;
  std::vector<int> parent_joint_;
  std::vector<Joint> joints_;  // parent before child
  std::vector<Dof> dofs_;
  // For each link, the joints on the path from the root to it (root side first).
  std::vector<std::vector<int>> link_chain_joints_;
  std::optional<PlanarBase> planar_base_;
  int urdf_root_link_ = 0;
};

}  // namespace self_collision_avoidance
