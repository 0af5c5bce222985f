// The shipped robot: urdf/humanoid.urdf and the model sections of config/humanoid.yaml.
//
// Checks that the two files load, that the capsule model mirrors the URDF collision geometry
// one to one and covers every link that has any, that every coarse primitive contains its fine
// primitives (so that a coarse distance outside the warning zone proves the fine one is too,
// paper Section II), that the right arm mirrors the left, and that the rest posture (the
// default joint center, paper eq. 4 and Fig. 5a) keeps every checked pair outside the yellow
// zone while the joint limits still let the arms reach the red zone against the body (else the
// avoidance would have nothing to do). Distances are computed here independently of the
// library's distance code: closest points of two segments, Ericson, Real-Time Collision
// Detection, Section 5.1.9.
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
const std::string kUrdfPath = std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf";
const std::string kYamlPath = std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml";

// The 21 DOF of the paper's whole-body model (Section IV), names fixed by the project.
const std::vector<std::string> kDofNames = {
  "walk_x", "walk_y", "walk_yaw",                                              // walking
  "body_x", "body_y", "body_z", "body_roll", "body_pitch", "body_yaw",         // virtual legs
  "head_yaw", "head_pitch",                                                    // head
  "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow", "l_wrist_yaw",
  "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow", "r_wrist_yaw",
};

struct Fixture : public ::testing::Test
{
  static void SetUpTestSuite()
  {
    model = std::make_unique<sca::KinematicModel>(sca::KinematicModel::fromUrdfFile(kUrdfPath));
    yaml = sca::loadYamlFile(kYamlPath);
    config = std::make_unique<sca::RobotConfig>(sca::parseRobotConfig(yaml, *model));
  }
  static void TearDownTestSuite()
  {
    config.reset();
    model.reset();
  }
  static std::unique_ptr<sca::KinematicModel> model;
  static std::unique_ptr<sca::RobotConfig> config;
  static YAML::Node yaml;
};
std::unique_ptr<sca::KinematicModel> Fixture::model;
std::unique_ptr<sca::RobotConfig> Fixture::config;
YAML::Node Fixture::yaml;

// Closest distance between the segments p1-q1 and p2-q2 (Ericson 5.1.9, ClosestPtSegmentSegment);
// either segment may be degenerate (a point).
double segmentSegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                              const Eigen::Vector3d& p2, const Eigen::Vector3d& q2)
{
  const double eps = 1e-12;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps)
    return r.norm();
  if (a <= eps)
  {
    t = std::clamp(f / e, 0.0, 1.0);
  }
  else
  {
    const double c = d1.dot(r);
    if (e <= eps)
    {
      s = std::clamp(-c / a, 0.0, 1.0);
    }
    else
    {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0)
      {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      }
      else if (t > 1.0)
      {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return segmentSegmentDistance(p, p, a, b);
}

// Surface distance of two primitives placed by their link poses (negative: penetration depth
// along the closest segment points).
double primitiveDistance(const sca::Primitive& pa, const Eigen::Isometry3d& ta, const sca::Primitive& pb,
                         const Eigen::Isometry3d& tb)
{
  return segmentSegmentDistance(ta * pa.a, ta * pa.b, tb * pb.a, tb * pb.b) - pa.radius - pb.radius;
}

// Fine-model distance of two segments (minimum over fine x fine), paper Section II.
double fineDistance(const sca::Segment& a, const sca::Segment& b, const sca::KinematicState& state)
{
  double best = std::numeric_limits<double>::infinity();
  for (const sca::Primitive& pa : a.fine)
    for (const sca::Primitive& pb : b.fine)
      best = std::min(best, primitiveDistance(pa, state.link_poses[a.link_index], pb,
                                              state.link_poses[b.link_index]));
  return best;
}

double coarseDistance(const sca::Segment& a, const sca::Segment& b, const sca::KinematicState& state)
{
  return primitiveDistance(a.coarse, state.link_poses[a.link_index], b.coarse, state.link_poses[b.link_index]);
}

// A URDF collision element as a primitive in its link frame: a cylinder becomes the capsule
// between its end-cap centres, a sphere a sphere. Returns false for any other geometry.
bool collisionAsPrimitive(const urdf::Collision& collision, sca::Primitive& out)
{
  const urdf::Pose& pose = collision.origin;
  const Eigen::Vector3d position(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (collision.geometry->type == urdf::Geometry::SPHERE)
  {
    const auto& sphere = static_cast<const urdf::Sphere&>(*collision.geometry);
    out.is_sphere = true;
    out.a = out.b = position;
    out.radius = sphere.radius;
    return true;
  }
  if (collision.geometry->type == urdf::Geometry::CYLINDER)
  {
    const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
    const Eigen::Vector3d half_axis = rotation * Eigen::Vector3d(0.0, 0.0, 0.5 * cylinder.length);
    out.is_sphere = false;
    out.a = position - half_axis;
    out.b = position + half_axis;
    out.radius = cylinder.radius;
    return true;
  }
  return false;
}

bool samePrimitive(const sca::Primitive& p, const sca::Primitive& q, double tol)
{
  if (std::abs(p.radius - q.radius) > tol)
    return false;
  // A capsule's end points may be listed in either order.
  const bool same_order = (p.a - q.a).norm() < tol && (p.b - q.b).norm() < tol;
  const bool swapped = (p.a - q.b).norm() < tol && (p.b - q.a).norm() < tol;
  return same_order || swapped;
}

// The fine primitive lies inside the coarse one: both are convex hulls of their end-point
// spheres, so it suffices that each end sphere of `inner` lies inside `outer`.
double containmentSlack(const sca::Primitive& outer, const sca::Primitive& inner)
{
  double slack = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& end : {inner.a, inner.b})
    slack = std::min(slack, outer.radius - (pointSegmentDistance(end, outer.a, outer.b) + inner.radius));
  return slack;
}

Eigen::VectorXd named(const sca::KinematicModel& model, Eigen::VectorXd q,
                      const std::map<std::string, double>& values)
{
  for (const auto& [name, value] : values)
  {
    const int dof = model.dofIndex(name);
    EXPECT_GE(dof, 0) << name;
    if (dof >= 0)
      q[dof] = value;
  }
  return q;
}

Eigen::Vector3d mirrorY(const Eigen::Vector3d& p)
{
  return Eigen::Vector3d(p.x(), -p.y(), p.z());
}
}  // namespace

TEST_F(Fixture, UrdfHasThe21DofOfThePaper)
{
  ASSERT_EQ(model->dofCount(), 21);
  std::set<std::string> names;
  for (const sca::Dof& dof : model->dofs())
    names.insert(dof.name);
  EXPECT_EQ(names, std::set<std::string>(kDofNames.begin(), kDofNames.end()));

  for (const char* name : {"walk_x", "walk_y", "body_x", "body_y", "body_z"})
    EXPECT_EQ(model->dofs()[model->dofIndex(name)].type, sca::JointType::Prismatic) << name;
  for (const sca::Dof& dof : model->dofs())
  {
    EXPECT_LT(dof.lower, dof.upper) << dof.name;
    EXPECT_GT(dof.max_velocity, 0.0) << dof.name;
  }
  for (const char* frame : {"odom", "base_link", "torso", "head", "l_wrist", "r_wrist", "l_sole", "r_sole"})
    EXPECT_GE(model->linkIndex(frame), 0) << frame;
  EXPECT_EQ(model->linkName(model->rootLink()), "odom");
}

TEST_F(Fixture, ProportionsAreAsimoLike)
{
  sca::KinematicState state = model->makeState();
  model->forwardKinematics(Eigen::VectorXd::Zero(model->dofCount()), state);
  auto position = [&](const std::string& link) { return state.link_poses[model->linkIndex(link)].translation(); };
  // The soles lie on the ground when the body DOFs are zero.
  EXPECT_NEAR(position("l_sole").z(), 0.0, 1e-12);
  EXPECT_NEAR(position("r_sole").z(), 0.0, 1e-12);
  EXPECT_NEAR(position("base_link").z(), 0.62, 0.03);
  EXPECT_NEAR(position("l_thigh").z(), 0.60, 0.03);  // hip joint
  EXPECT_NEAR(position("l_shoulder_pitch_link").z(), 1.0, 0.03);
  // At zero the arm hangs straight down; shoulder to wrist is the reach of the arm.
  const Eigen::Vector3d arm = position("l_wrist") - position("l_shoulder_pitch_link");
  EXPECT_NEAR(arm.normalized().z(), -1.0, 1e-9);
  EXPECT_NEAR(arm.norm(), 0.42, 0.03);
  // The top of the head (highest point of its primitives) is at about 1.3 m.
  const sca::Segment& head = config->capsules.segments[config->capsules.segmentIndex("head")];
  double top = -1.0;
  for (const sca::Primitive& p : head.fine)
    for (const Eigen::Vector3d& end : {p.a, p.b})
      top = std::max(top, (state.link_poses[head.link_index] * end).z() + p.radius);
  EXPECT_NEAR(top, 1.30, 0.03);
}

TEST_F(Fixture, RightArmMirrorsTheLeft)
{
  const std::vector<std::string> joints = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_yaw"};
  // Mirroring in the sagittal (x-z) plane keeps rotations about y and negates those about x, z.
  const std::map<std::string, double> sign = {
    {"shoulder_pitch", 1.0}, {"shoulder_roll", -1.0}, {"shoulder_yaw", -1.0}, {"elbow", 1.0}, {"wrist_yaw", -1.0}};
  for (const std::string& joint : joints)
  {
    const sca::Dof& l = model->dofs()[model->dofIndex("l_" + joint)];
    const sca::Dof& r = model->dofs()[model->dofIndex("r_" + joint)];
    if (sign.at(joint) > 0)
    {
      EXPECT_DOUBLE_EQ(r.lower, l.lower) << joint;
      EXPECT_DOUBLE_EQ(r.upper, l.upper) << joint;
    }
    else
    {
      EXPECT_DOUBLE_EQ(r.lower, -l.upper) << joint;
      EXPECT_DOUBLE_EQ(r.upper, -l.lower) << joint;
    }
    EXPECT_DOUBLE_EQ(r.max_velocity, l.max_velocity) << joint;
  }

  // Mirrored joint vectors put the right arm's links where the mirror image of the left's are.
  sca::KinematicState state = model->makeState();
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial)
  {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dofCount());
    for (const std::string& joint : joints)
    {
      const sca::Dof& l = model->dofs()[model->dofIndex("l_" + joint)];
      const double u = static_cast<double>(std::rand()) / RAND_MAX;
      q[model->dofIndex("l_" + joint)] = l.lower + u * (l.upper - l.lower);
      q[model->dofIndex("r_" + joint)] = sign.at(joint) * q[model->dofIndex("l_" + joint)];
    }
    model->forwardKinematics(q, state);
    for (const std::string link : {"upper_arm", "forearm", "hand", "wrist"})
    {
      const Eigen::Isometry3d& tl = state.link_poses[model->linkIndex("l_" + link)];
      const Eigen::Isometry3d& tr = state.link_poses[model->linkIndex("r_" + link)];
      EXPECT_LT((tr.translation() - mirrorY(tl.translation())).norm(), 1e-12) << link;
      // A point off the link axis checks the orientation too.
      const Eigen::Vector3d off(0.03, 0.02, -0.05);
      EXPECT_LT((tr * mirrorY(off) - mirrorY(tl * off)).norm(), 1e-12) << link;
    }
  }
}

TEST_F(Fixture, YamlLoadsWithThePapersZonesAndBothEffectors)
{
  EXPECT_DOUBLE_EQ(config->zones.warning_zone, 0.100);
  EXPECT_DOUBLE_EQ(config->zones.yellow_zone, 0.050);
  EXPECT_DOUBLE_EQ(config->zones.red_zone, 0.003);
  ASSERT_EQ(config->effectors.size(), 2u);
  std::map<std::string, std::string> effectors;
  for (const sca::Effector& e : config->effectors)
    effectors[e.name] = e.frame;
  EXPECT_EQ(effectors["left_arm"], "l_wrist");
  EXPECT_EQ(effectors["right_arm"], "r_wrist");
  for (const sca::Segment& segment : config->capsules.segments)
    EXPECT_LE(segment.fine.size(), static_cast<std::size_t>(sca::kMaxFinePrimitives)) << segment.link;
}

TEST_F(Fixture, CapsuleModelMirrorsEveryUrdfCollisionElement)
{
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(kUrdfPath);
  ASSERT_TRUE(urdf_model);
  std::vector<urdf::LinkSharedPtr> links;
  urdf_model->getLinks(links);
  int links_with_collision = 0;
  for (const urdf::LinkSharedPtr& link : links)
  {
    if (link->collision_array.empty())
    {
      EXPECT_LT(config->capsules.segmentIndex(link->name), 0)
          << link->name << " has a segment but no collision geometry in the URDF";
      continue;
    }
    ++links_with_collision;
    const int index = config->capsules.segmentIndex(link->name);
    ASSERT_GE(index, 0) << "link " << link->name << " has collision geometry but no segment";
    const sca::Segment& segment = config->capsules.segments[index];
    ASSERT_EQ(segment.fine.size(), link->collision_array.size()) << link->name;
    std::vector<bool> matched(segment.fine.size(), false);
    for (std::size_t c = 0; c < link->collision_array.size(); ++c)
    {
      sca::Primitive primitive;
      ASSERT_TRUE(collisionAsPrimitive(*link->collision_array[c], primitive))
          << link->name << " collision " << c << " is neither a cylinder nor a sphere";
      bool found = false;
      for (std::size_t k = 0; k < segment.fine.size() && !found; ++k)
      {
        if (!matched[k] && samePrimitive(segment.fine[k], primitive, 1e-9))
          matched[k] = found = true;
      }
      EXPECT_TRUE(found) << link->name << " collision " << c << " (radius " << primitive.radius
                         << ") has no matching fine primitive";
    }
  }
  EXPECT_EQ(links_with_collision, static_cast<int>(config->capsules.segments.size()));
  EXPECT_EQ(links_with_collision, 15);  // pelvis, torso, head, 2 x (upper arm, forearm, hand, thigh, shin, foot)
}

TEST_F(Fixture, CoarsePrimitiveContainsEveryFinePrimitive)
{
  for (const sca::Segment& segment : config->capsules.segments)
    for (std::size_t k = 0; k < segment.fine.size(); ++k)
      EXPECT_GE(containmentSlack(segment.coarse, segment.fine[k]), -1e-9) << segment.link << " fine[" << k << "]";

  // Consequence the self distance relies on: the coarse distance never exceeds the fine one.
  sca::KinematicState state = model->makeState();
  std::srand(11);
  for (int trial = 0; trial < 200; ++trial)
  {
    Eigen::VectorXd q(model->dofCount());
    for (int i = 0; i < model->dofCount(); ++i)
    {
      const sca::Dof& dof = model->dofs()[i];
      const double u = static_cast<double>(std::rand()) / RAND_MAX;
      q[i] = std::max(dof.lower, -5.0) + u * (std::min(dof.upper, 5.0) - std::max(dof.lower, -5.0));
    }
    model->forwardKinematics(q, state);
    for (const sca::SegmentPair& pair : config->capsules.pairs)
    {
      const sca::Segment& a = config->capsules.segments[pair.a];
      const sca::Segment& b = config->capsules.segments[pair.b];
      EXPECT_LE(coarseDistance(a, b, state), fineDistance(a, b, state) + 1e-9) << a.link << " " << b.link;
    }
  }
}

TEST_F(Fixture, PairsTheMethodIsAboutAreChecked)
{
  // Forearm and hand against the body and the other arm: the pairs of the paper's Fig. 5 and 6.
  std::set<std::pair<std::string, std::string>> checked;
  for (const sca::SegmentPair& pair : config->capsules.pairs)
  {
    const std::string a = config->capsules.segments[pair.a].link, b = config->capsules.segments[pair.b].link;
    checked.insert({a, b});
    checked.insert({b, a});
  }
  for (const std::string side : {"l_", "r_"})
  {
    const std::string other = side == "l_" ? "r_" : "l_";
    for (const std::string part : {"forearm", "hand"})
    {
      for (const std::string& body : {std::string("torso"), std::string("base_link"), std::string("head"),
                                      side + "thigh", other + "thigh", other + "upper_arm",
                                      other + "forearm", other + "hand"})
        EXPECT_TRUE(checked.count({side + part, body})) << side + part << " - " << body << " is not checked";
    }
    EXPECT_TRUE(checked.count({side + "hand", side + "upper_arm"}));
  }
}

TEST_F(Fixture, RestPostureNamesEveryDofAndKeepsAwayFromTheLimits)
{
  const YAML::Node rest = yaml["rest_posture"];
  ASSERT_TRUE(rest.IsMap());
  for (const std::string& name : kDofNames)
    EXPECT_TRUE(rest[name].IsDefined()) << name << " missing from rest_posture";
  ASSERT_EQ(config->rest_posture.size(), model->dofCount());
  for (int i = 0; i < model->dofCount(); ++i)
  {
    const sca::Dof& dof = model->dofs()[i];
    const double margin = 0.1 * (dof.upper - dof.lower);
    EXPECT_GE(config->rest_posture[i], dof.lower + margin) << dof.name;
    EXPECT_LE(config->rest_posture[i], dof.upper - margin) << dof.name;
  }
}

TEST_F(Fixture, RestPostureIsOutsideTheYellowZone)
{
  sca::KinematicState state = model->makeState();
  model->forwardKinematics(config->rest_posture, state);
  double minimum = std::numeric_limits<double>::infinity();
  std::string closest;
  for (const sca::SegmentPair& pair : config->capsules.pairs)
  {
    const sca::Segment& a = config->capsules.segments[pair.a];
    const sca::Segment& b = config->capsules.segments[pair.b];
    const double d = fineDistance(a, b, state);
    EXPECT_GT(d, config->zones.yellow_zone) << a.link << " - " << b.link;
    if (d < minimum)
    {
      minimum = d;
      closest = a.link + " - " + b.link;
    }
  }
  std::cout << "rest posture: closest checked pair " << closest << " at " << minimum << " m" << std::endl;
  // The hands rest in front of the hips (Fig. 5a), not behind or above them.
  for (const std::string wrist : {"l_wrist", "r_wrist"})
  {
    const Eigen::Vector3d p = state.link_poses[model->linkIndex(wrist)].translation();
    const Eigen::Vector3d hip = state.link_poses[model->linkIndex(wrist[0] + std::string("_thigh"))].translation();
    EXPECT_GT(p.x(), hip.x() + 0.1) << wrist;
    EXPECT_LT(p.z(), hip.z() + 0.2) << wrist;
  }
}

TEST_F(Fixture, JointLimitsLetTheArmsReachTheRedZone)
{
  // Without such postures inside the joint limits the avoidance would have nothing to avoid.
  sca::KinematicState state = model->makeState();
  auto distance = [&](const std::string& a, const std::string& b) {
    const sca::CapsuleModel& c = config->capsules;
    return fineDistance(c.segments[c.segmentIndex(a)], c.segments[c.segmentIndex(b)], state);
  };
  for (const std::string side : {"l_", "r_"})
  {
    const double inward = side == "l_" ? -1.0 : 1.0;  // adduction / internal rotation sign
    const sca::Dof& roll = model->dofs()[model->dofIndex(side + "shoulder_roll")];
    const sca::Dof& yaw = model->dofs()[model->dofIndex(side + "shoulder_yaw")];
    // Stretched arm adducted to its limit: the forearm presses into the thigh and hip.
    model->forwardKinematics(named(*model, config->rest_posture,
                                   {{side + "shoulder_pitch", 0.0},
                                    {side + "shoulder_roll", inward < 0 ? roll.lower : roll.upper},
                                    {side + "shoulder_yaw", 0.0},
                                    {side + "elbow", 0.0}}),
                             state);
    EXPECT_LT(distance(side + "forearm", side + "thigh"), config->zones.red_zone) << side;
    // Bent elbow turned fully inwards: the hand reaches into the belly and pelvis.
    model->forwardKinematics(named(*model, config->rest_posture,
                                   {{side + "shoulder_pitch", -0.3},
                                    {side + "shoulder_yaw", inward < 0 ? yaw.lower : yaw.upper},
                                    {side + "elbow", -1.5}}),
                             state);
    EXPECT_LT(std::min(distance(side + "hand", "torso"), distance(side + "hand", "base_link")),
              config->zones.red_zone)
        << side;
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
