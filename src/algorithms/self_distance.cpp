// Self distance, paper Section II: every segment is a sphere-swept line (capsule) or a sphere;
// distances between all checked segment pairs are computed on a coarse model (one primitive per
// segment) and, for the pairs inside the warning zone, recomputed on the fine models (minimum
// over fine x fine primitives).
//
// FCL 0.7 notes that shape this file (each one checked by test/unit/self_distance_test.cpp):
// - The narrow phase is FCL's closed-form routines for these shapes, called directly
//   (fcl::detail::capsuleCapsuleDistance, sphereCapsuleDistance, sphereSphereDistance). The
//   generic fcl::distance() dispatches a capsule/sphere pair to the very same routines (with
//   enable_signed_distance = false) but costs ~3x as much per call (lookup table, traversal
//   node, request copy: ~100 ns against ~35 ns per capsule pair, test/benchmark), which alone
//   would exceed the cycle budget. Neither path touches the heap. With
//   enable_signed_distance = true fcl::distance sends every pair through libccd's GJK/EPA
//   instead: hundreds of heap allocations per call and an iterative, tolerance-limited answer.
// - capsule-capsule: FCL returns the signed distance itself (negative = penetration depth) and
//   witness points. sphere-capsule and sphere-sphere: when the primitives touch or intersect FCL
//   returns only the sentinel -1 and no points. For every pair at or near contact we therefore
//   take the contact geometry from the core segments in closed form (segment_distance.h): the
//   penetration depth for sphere pairs, and for every pair the normal from the segment axes and
//   the witness points.
// - The witness points of all three routines are in the common (root) frame, not in the shapes'
//   local frames (the tests check this against the closed form on rotated, translated shapes).
// - Robot-obstacle pairs (the paper's outlook): FCL's own GJK (GJKSolver_indep, which takes the
//   closed forms above for sphere and capsule pairs and sphere-box, sphere-cylinder) for boxes,
//   cylinders and cones, with its witness points in the root frame too. In contact GJK gives -1
//   and no points: such a pair is reported at distance 0 (red), its normal from the segment's
//   axis towards the obstacle's centre (sphere obstacles: the closed form, with the depth). Far
//   obstacles are culled by their bounding sphere before any narrow phase.
// - The point cloud: octomap's octree and its box query, the voxels as spheres in closed form
//   (evaluateCloud). FCL's octree distance (fcl::OcTree) was measured too slow for the cycle
//   with a 10 000-point cloud, and its witness points are not in the root frame.
#include <self_collision_avoidance/self_distance.h>

#include <self_collision_avoidance/segment_distance.h>

#include "obstacle_cloud_impl.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_sphere.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace self_collision_avoidance
{
namespace
{
// Above this gap (m) the direction between FCL's witness points defines the normal (its rounding
// error is ~1e-16 m / gap, i.e. < 1e-9 rad here). At or below it (contact, penetration, or a gap
// too small for a precise direction) the core segments do, whose closest points are at least
// the two radii apart.
constexpr double kWitnessDirectionGap = 1e-6;

// The FCL shape frame of a primitive in its link frame: FCL's capsule is centred on its origin
// along local z, so the frame sits at the midpoint of a-b with z along b - a.
Eigen::Isometry3d shapeFrame(const Primitive& primitive)
{
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  if (primitive.is_sphere)
  {
    frame.translation() = primitive.a;
    return frame;
  }
  frame.translation() = 0.5 * (primitive.a + primitive.b);
  const Eigen::Vector3d axis = primitive.b - primitive.a;
  if (axis.norm() > 0.0)  // a zero-length capsule keeps the identity (any axis is its axis)
    frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return frame;
}

// The ordering of the minimum: a distance that is not a number comes first, so that it becomes
// the minimum and its zone is red (Zones::classify): a failed narrow phase is never dropped as
// "far", and the avoidance refuses the result (no motion on an unknown distance).
bool nearer(double candidate, double best)
{
  if (std::isnan(candidate))
    return !std::isnan(best);
  return candidate < best;
}

Eigen::Vector3d toLinkFrame(const Eigen::Isometry3d& link_pose, const Eigen::Vector3d& point)
{
  return link_pose.linear().transpose() * (point - link_pose.translation());
}

}  // namespace

struct SelfDistanceCalculator::Impl
{
  // One primitive: its FCL shape (built once) and its root-frame pose (updated per cycle).
  struct Slot
  {
    int link;
    Primitive primitive;            // in the link frame
    Eigen::Isometry3d shape_frame;  // FCL shape frame in the link frame
    fcl::Transform3d pose = fcl::Transform3d::Identity();  // FCL shape frame in the root frame
    std::unique_ptr<fcl::Capsuled> capsule;  // exactly one of the two is set
    std::unique_ptr<fcl::Sphered> sphere;
  };
  struct SegmentSlots
  {
    int link;
    int coarse;      // index into slots
    int fine_begin;  // fine primitives: slots [fine_begin, fine_begin + fine_count)
    int fine_count;
  };
  // The result of one narrow-phase call, root frame. The normal is computed only for the results
  // that are reported (has_normal false: it is the direction from point_a to point_b).
  struct Candidate
  {
    double distance;
    Eigen::Vector3d point_a;
    Eigen::Vector3d point_b;
    Eigen::Vector3d normal;
    bool has_normal;
    int primitive_a;
    int primitive_b;
  };

  // One primitive obstacle: its FCL shape and root-frame pose.
  struct ObstacleSlot
  {
    PrimitiveObstacle obstacle;
    std::unique_ptr<fcl::Sphered> sphere;  // exactly one of these is set
    std::unique_ptr<fcl::Boxd> box;
    std::unique_ptr<fcl::Cylinderd> cylinder;
    std::unique_ptr<fcl::Coned> cone;
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    double bound_radius = 0.0;  // of the sphere around the centre that holds the shape
  };

  Zones zones;
  ObstacleConfig obstacle_config;
  std::vector<ObstacleSlot> obstacles;
  std::vector<std::string> obstacle_names;
  std::shared_ptr<const ObstacleCloud> cloud;
  std::vector<Eigen::Vector3d> segment_centres;  // per-cycle scratch of computeObstacles
  std::vector<double> segment_radii;
  fcl::detail::GJKSolver_indep<double> gjk;
  int link_count = 0;
  std::vector<Slot> slots;
  std::vector<SegmentSlots> segments;
  std::vector<SegmentPair> pairs;
  // Per-cycle scratch (compute() is therefore not reentrant on one instance): the cycle at which
  // each segment's fine primitives were last posed, so only segments in a warning-zone pair pay
  // for their fine transforms.
  std::vector<std::uint64_t> fine_posed_cycle;
  std::uint64_t cycle = 0;

  int addSlot(const Segment& segment, const Primitive& primitive)
  {
    Slot slot;
    slot.link = segment.link_index;
    slot.primitive = primitive;
    slot.shape_frame = shapeFrame(primitive);
    if (primitive.is_sphere)
      slot.sphere = std::make_unique<fcl::Sphered>(primitive.radius);
    else
      slot.capsule = std::make_unique<fcl::Capsuled>(primitive.radius, (primitive.b - primitive.a).norm());
    slots.push_back(std::move(slot));
    return static_cast<int>(slots.size()) - 1;
  }

  void pose(int slot_index, const KinematicState& state)
  {
    Slot& slot = slots[slot_index];
    const Eigen::Isometry3d& link_pose = state.link_poses[slot.link];
    // pose = link_pose * shape_frame, written out so that it stays inline and leaves the
    // constant bottom row of the 4x4 storage alone.
    slot.pose.translation().noalias() = link_pose.linear() * slot.shape_frame.translation();
    slot.pose.translation() += link_pose.translation();
    if (slot.capsule)  // FCL's sphere routines read only the centre
      slot.pose.linear().noalias() = link_pose.linear().lazyProduct(slot.shape_frame.linear());
  }

  void poseFine(int segment_index, const KinematicState& state)
  {
    if (fine_posed_cycle[segment_index] == cycle)
      return;
    fine_posed_cycle[segment_index] = cycle;
    const SegmentSlots& segment = segments[segment_index];
    for (int i = 0; i < segment.fine_count; ++i)
      pose(segment.fine_begin + i, state);
  }

  // One narrow-phase call between two posed primitives. With contact_geometry false a result at
  // or near contact keeps FCL's distance only (the coarse pass: such a pair is inside the
  // warning zone and is recomputed on the fine model anyway; FCL's -1 for sphere pairs in
  // contact is below any warning zone too).
  void evaluate(int slot_a, int slot_b, const KinematicState& state, Candidate& out, bool contact_geometry = true) const
  {
    const Slot& a = slots[slot_a];
    const Slot& b = slots[slot_b];
    // FCL's closed form for the shape pair; witness points in the root frame.
    double distance;
    if (a.capsule && b.capsule)
      fcl::detail::capsuleCapsuleDistance(*a.capsule, a.pose, *b.capsule, b.pose, &distance, &out.point_a, &out.point_b);
    else if (a.sphere && b.capsule)
      fcl::detail::sphereCapsuleDistance(*a.sphere, a.pose, *b.capsule, b.pose, &distance, &out.point_a, &out.point_b);
    else if (a.capsule && b.sphere)
      fcl::detail::sphereCapsuleDistance(*b.sphere, b.pose, *a.capsule, a.pose, &distance, &out.point_b, &out.point_a);
    else
      fcl::detail::sphereSphereDistance(*a.sphere, a.pose, *b.sphere, b.pose, &distance, &out.point_a, &out.point_b);
    if (distance > kWitnessDirectionGap || !contact_geometry)
    {
      out.distance = distance;
      out.has_normal = false;
      return;
    }
    // Near contact, contact or penetration: the core segments in the root frame give the normal
    // (from the segment axes when they touch), the witness points and, for sphere pairs in
    // contact (where FCL only says -1), the penetration depth.
    const Eigen::Isometry3d& pose_a = state.link_poses[a.link];
    const Eigen::Isometry3d& pose_b = state.link_poses[b.link];
    const SweptLineDistance contact =
        sweptLineDistance(pose_a * a.primitive.a, pose_a * a.primitive.b, a.primitive.radius,
                          pose_b * b.primitive.a, pose_b * b.primitive.b, b.primitive.radius);
    const bool fcl_gave_no_depth = (a.sphere || b.sphere) && distance <= 0.0;
    out.distance = fcl_gave_no_depth ? contact.distance : distance;
    out.point_a = contact.point_a;
    out.point_b = contact.point_b;
    out.normal = contact.normal;
    out.has_normal = true;
  }

  // The distance of a posed robot primitive to an obstacle's shape, by FCL (closed form where it
  // has one, else GJK). False: in contact (FCL gives no distance or points).
  template <typename Shape>
  bool obstacleDistance(const Slot& a, const Shape& shape, const fcl::Transform3d& pose, double& distance,
                        Eigen::Vector3d& point_a, Eigen::Vector3d& point_b) const
  {
    bool separate;
    if (a.capsule)
      separate = gjk.shapeDistance(*a.capsule, a.pose, shape, pose, &distance, &point_a, &point_b);
    else
      separate = gjk.shapeDistance(*a.sphere, a.pose, shape, pose, &distance, &point_a, &point_b);
    return separate && distance > kWitnessDirectionGap;
  }

  // Contact geometry of a robot primitive with an obstacle centred at `centre` (root frame): the
  // normal from the core segment's nearest point towards the centre, the points on the
  // primitive's surface; distance as given.
  static void contactWithCentre(const Slot& a, const KinematicState& state, const Eigen::Vector3d& centre,
                                double distance, Candidate& out)
  {
    const Eigen::Isometry3d& pose_a = state.link_poses[a.link];
    const Eigen::Vector3d a0 = pose_a * a.primitive.a;
    const Eigen::Vector3d a1 = pose_a * a.primitive.b;
    const SegmentClosestPoints core = closestPointsSegmentSegment(a0, a1, centre, centre);
    out.normal = contactNormal(core.point_a, core.point_b, a1 - a0, Eigen::Vector3d::Zero());
    out.point_a = core.point_a + a.primitive.radius * out.normal;
    out.point_b = out.point_a + std::max(distance, 0.0) * out.normal;
    out.distance = distance;
    out.has_normal = true;
  }

  void evaluateObstacle(int slot_a, const ObstacleSlot& o, const KinematicState& state, Candidate& out) const
  {
    const Slot& a = slots[slot_a];
    double distance = 0.0;
    bool separate = false;
    if (o.sphere)
    {
      // The closed form of a swept line and a point, which also gives the depth in contact.
      const Eigen::Isometry3d& pose_a = state.link_poses[a.link];
      const Eigen::Vector3d centre = o.pose.translation();
      const SweptLineDistance d = sweptLineDistance(pose_a * a.primitive.a, pose_a * a.primitive.b, a.primitive.radius,
                                                    centre, centre, o.obstacle.size.x());
      out.distance = d.distance;
      out.point_a = d.point_a;
      out.point_b = d.point_b;
      out.normal = d.normal;
      out.has_normal = true;
      return;
    }
    if (o.box)
      separate = obstacleDistance(a, *o.box, o.pose, distance, out.point_a, out.point_b);
    else if (o.cylinder)
      separate = obstacleDistance(a, *o.cylinder, o.pose, distance, out.point_a, out.point_b);
    else
      separate = obstacleDistance(a, *o.cone, o.pose, distance, out.point_a, out.point_b);
    if (separate)
    {
      out.distance = distance;
      out.has_normal = false;
      return;
    }
    contactWithCentre(a, state, o.pose.translation(), 0.0, out);
  }

  // The cloud: its occupied voxels within `range` of the primitive, from octomap's box query, each
  // as the sphere around its cube (radius half the cube's diagonal: never nearer than the cube,
  // so on the safe side by at most 0.37 voxel edges), in closed form. Farther voxels are not
  // searched: out.distance is inf when none is within range.
  void evaluateCloud(int slot_a, const KinematicState& state, double range, Candidate& out) const
  {
    const Slot& a = slots[slot_a];
    const octomap::OcTree& tree = *cloud->impl().octomap;
    const Eigen::Isometry3d& pose_a = state.link_poses[a.link];
    const Eigen::Vector3d a0 = pose_a * a.primitive.a;
    const Eigen::Vector3d a1 = pose_a * a.primitive.b;
    const double voxel_radius = 0.5 * std::sqrt(3.0) * tree.getResolution();
    const double reach = a.primitive.radius + range + voxel_radius;
    const Eigen::Vector3d lo = a0.cwiseMin(a1).array() - reach;
    const Eigen::Vector3d hi = a0.cwiseMax(a1).array() + reach;
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_centre = Eigen::Vector3d::Zero();
    for (auto it = tree.begin_leafs_bbx(octomap::point3d(static_cast<float>(lo.x()), static_cast<float>(lo.y()),
                                                         static_cast<float>(lo.z())),
                                        octomap::point3d(static_cast<float>(hi.x()), static_cast<float>(hi.y()),
                                                         static_cast<float>(hi.z())));
         it != tree.end_leafs_bbx(); ++it)
    {
      if (!tree.isNodeOccupied(*it))
        continue;
      const Eigen::Vector3d centre(it.getX(), it.getY(), it.getZ());
      const double d = closestPointsSegmentSegment(a0, a1, centre, centre).distance;
      if (d < best)
      {
        best = d;
        best_centre = centre;
      }
    }
    if (!std::isfinite(best) || best - a.primitive.radius - voxel_radius > range)
    {
      out.distance = std::numeric_limits<double>::infinity();
      out.has_normal = false;
      return;
    }
    const SweptLineDistance d = sweptLineDistance(a0, a1, a.primitive.radius, best_centre, best_centre, voxel_radius);
    out.distance = d.distance;
    out.point_a = d.point_a;
    out.point_b = d.point_b;
    out.normal = d.normal;
    out.has_normal = true;
  }

  // A lower bound on the distance of segment slot `slot_a` (posed) to a sphere of `radius` at
  // `centre`: the cull before the narrow phase.
  double lowerBound(int slot_a, const KinematicState& state, const Eigen::Vector3d& centre, double radius) const
  {
    const Slot& a = slots[slot_a];
    const Eigen::Isometry3d& pose_a = state.link_poses[a.link];
    const SegmentClosestPoints core =
        closestPointsSegmentSegment(pose_a * a.primitive.a, pose_a * a.primitive.b, centre, centre);
    return core.distance - a.primitive.radius - radius;
  }

  void fillObstacle(const Candidate& candidate, int segment, int obstacle, Layer layer, const KinematicState& state,
                    PairDistance& out) const
  {
    out.pair = -1;
    out.segment_a = segment;
    out.segment_b = -1;
    out.link_a = segments[segment].link;
    out.link_b = -1;
    out.obstacle = obstacle;
    out.primitive_a = candidate.primitive_a;
    out.primitive_b = -1;
    out.point_a = candidate.point_a;
    out.point_b = candidate.point_b;
    out.point_a_local = toLinkFrame(state.link_poses[out.link_a], candidate.point_a);
    out.point_b_local = candidate.point_b;
    out.normal = candidate.has_normal ? candidate.normal : (candidate.point_b - candidate.point_a).normalized();
    out.distance = candidate.distance;
    out.layer = layer;
  }

  // Every segment against every obstacle and the cloud (coarse, then fine inside the obstacle
  // warning zone), as compute() does for the self pairs.
  void computeObstacles(const KinematicState& state, SelfDistanceResult& result)
  {
    result.obstacle_minimum = PairDistance();
    result.obstacle_evaluations = 0;
    if (result.obstacle_names != obstacle_names)
      result.obstacle_names = obstacle_names;  // only when the set changed: no allocation otherwise
    const bool has_cloud = cloud && !cloud->impl().empty;
    if (obstacles.empty() && !has_cloud)
      return;
    const double warning_zone = obstacle_config.zones.warning_zone;
    Candidate best;
    best.distance = std::numeric_limits<double>::infinity();
    int best_segment = -1;
    int best_obstacle = -1;
    Layer best_layer = Layer::Coarse;
    Candidate coarse;
    Candidate fine;
    Candidate fine_best;
    const int obstacle_count = static_cast<int>(obstacles.size());
    const int segment_count = static_cast<int>(segments.size());
    // The sphere around each coarse primitive, this cycle.
    for (int s = 0; s < segment_count; ++s)
    {
      const Slot& slot = slots[segments[s].coarse];
      const Eigen::Isometry3d& pose = state.link_poses[slot.link];
      const Eigen::Vector3d a = pose * slot.primitive.a;
      const Eigen::Vector3d b = pose * slot.primitive.b;
      segment_centres[s] = 0.5 * (a + b);
      segment_radii[s] = 0.5 * (b - a).norm() + slot.primitive.radius;
    }
    for (int o = (has_cloud ? -1 : 0); o < obstacle_count; ++o)
    {
      const int obstacle_index = o < 0 ? kCloudObstacle : o;
      for (int s = 0; s < segment_count; ++s)
      {
        const SegmentSlots& segment = segments[s];
        const auto evaluate_slot = [&](int slot, Candidate& out) {
          ++result.obstacle_evaluations;
          if (o < 0)
            evaluateCloud(slot, state, warning_zone, out);
          else
            evaluateObstacle(slot, obstacles[o], state, out);
        };
        if (o >= 0)
        {
          // Cull: no narrow phase for a segment whose bound is beyond both the warning zone and
          // the nearest pair so far (its distance could change neither); the spheres around the
          // two first, then the segment's axis.
          const Eigen::Vector3d& centre = obstacles[o].pose.translation();
          const double limit = std::max(warning_zone, best.distance);
          const double sphere_bound = (centre - segment_centres[s]).norm() - segment_radii[s] - obstacles[o].bound_radius;
          if (sphere_bound >= limit)
            continue;
          const double bound = lowerBound(segment.coarse, state, centre, obstacles[o].bound_radius);
          if (bound >= warning_zone && !nearer(bound, best.distance))
            continue;
        }
        evaluate_slot(segment.coarse, coarse);
        if (!(coarse.distance < warning_zone))
        {
          if (nearer(coarse.distance, best.distance))
          {
            best = coarse;
            best.primitive_a = -1;
            best_segment = s;
            best_obstacle = obstacle_index;
            best_layer = Layer::Coarse;
          }
          continue;
        }
        poseFine(s, state);
        fine_best.distance = std::numeric_limits<double>::infinity();
        for (int i = 0; i < segment.fine_count; ++i)
        {
          evaluate_slot(segment.fine_begin + i, fine);
          if (nearer(fine.distance, fine_best.distance))
          {
            fine_best = fine;
            fine_best.primitive_a = i;
          }
        }
        // The cloud is searched within the warning zone only: a segment whose coarse primitive
        // has a voxel inside it while none of its fine primitives does is farther than the
        // warning zone, and makes no pair.
        if (!std::isfinite(fine_best.distance) && o < 0)
          continue;
        result.pairs.emplace_back();
        fillObstacle(fine_best, s, obstacle_index, Layer::Fine, state, result.pairs.back());
        if (nearer(fine_best.distance, best.distance))
        {
          best = fine_best;
          best_segment = s;
          best_obstacle = obstacle_index;
          best_layer = Layer::Fine;
        }
      }
    }
    if (best_segment >= 0)
      fillObstacle(best, best_segment, best_obstacle, best_layer, state, result.obstacle_minimum);
  }

  void fill(const Candidate& candidate, int pair_index, Layer layer, const KinematicState& state,
            PairDistance& out) const
  {
    out.obstacle = -1;
    const SegmentPair& pair = pairs[pair_index];
    out.pair = pair_index;
    out.segment_a = pair.a;
    out.segment_b = pair.b;
    out.link_a = segments[pair.a].link;
    out.link_b = segments[pair.b].link;
    out.primitive_a = candidate.primitive_a;
    out.primitive_b = candidate.primitive_b;
    out.point_a = candidate.point_a;
    out.point_b = candidate.point_b;
    out.point_a_local = toLinkFrame(state.link_poses[out.link_a], candidate.point_a);
    out.point_b_local = toLinkFrame(state.link_poses[out.link_b], candidate.point_b);
    out.normal = candidate.has_normal ? candidate.normal : (candidate.point_b - candidate.point_a).normalized();
    out.distance = candidate.distance;
    out.layer = layer;
  }
};

namespace
{
ObstacleConfig defaultObstacleConfig(const Zones& zones)
{
  ObstacleConfig config;
  config.zones = zones;
  return config;
}
}  // namespace

SelfDistanceCalculator::SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones)
  : SelfDistanceCalculator(model, capsules, zones, defaultObstacleConfig(zones))
{
}

SelfDistanceCalculator::SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                                               const ObstacleConfig& obstacles)
  : impl_(std::make_unique<Impl>())
{
  validateZones(zones, "zones");
  validateObstacleConfig(obstacles, "obstacles");
  impl_->zones = zones;
  impl_->obstacle_config = obstacles;
  impl_->link_count = model.linkCount();

  const int segment_count = static_cast<int>(capsules.segments.size());
  for (int s = 0; s < segment_count; ++s)
  {
    const Segment& segment = capsules.segments[s];
    if (segment.link_index < 0 || segment.link_index >= model.linkCount())
      throw std::invalid_argument("SelfDistanceCalculator: segments[" + std::to_string(s) + "] (" + segment.link +
                                  "): link index " + std::to_string(segment.link_index) +
                                  " is not a link of the kinematic model");
    Impl::SegmentSlots slots;
    slots.link = segment.link_index;
    slots.coarse = impl_->addSlot(segment, segment.coarse);
    slots.fine_begin = static_cast<int>(impl_->slots.size());
    if (segment.fine.empty())  // robot_config.h promises a non-empty fine model; be safe anyway
      impl_->addSlot(segment, segment.coarse);
    for (const Primitive& primitive : segment.fine)
      impl_->addSlot(segment, primitive);
    slots.fine_count = static_cast<int>(impl_->slots.size()) - slots.fine_begin;
    impl_->segments.push_back(slots);
  }
  for (std::size_t k = 0; k < capsules.pairs.size(); ++k)
  {
    const SegmentPair& pair = capsules.pairs[k];
    if (pair.a < 0 || pair.b < 0 || pair.a >= segment_count || pair.b >= segment_count || pair.a == pair.b)
      throw std::invalid_argument("SelfDistanceCalculator: pairs[" + std::to_string(k) + "] = (" + std::to_string(pair.a) +
                                  ", " + std::to_string(pair.b) + ") does not name two segments");
  }
  impl_->pairs = capsules.pairs;
  impl_->fine_posed_cycle.assign(segment_count, 0);
  impl_->segment_centres.assign(segment_count, Eigen::Vector3d::Zero());
  impl_->segment_radii.assign(segment_count, 0.0);
}

SelfDistanceCalculator::~SelfDistanceCalculator() = default;
SelfDistanceCalculator::SelfDistanceCalculator(SelfDistanceCalculator&&) noexcept = default;
SelfDistanceCalculator& SelfDistanceCalculator::operator=(SelfDistanceCalculator&&) noexcept = default;

SelfDistanceResult SelfDistanceCalculator::makeResult() const
{
  SelfDistanceResult result;
  const std::size_t obstacle_pairs =
      impl_->segments.size() * (static_cast<std::size_t>(impl_->obstacle_config.max_count) + 1);
  result.pairs.reserve(impl_->pairs.size() + obstacle_pairs);
  result.obstacle_names.reserve(static_cast<std::size_t>(impl_->obstacle_config.max_count) + 1);
  return result;
}

void SelfDistanceCalculator::setObstacles(const std::vector<PrimitiveObstacle>& obstacles)
{
  if (static_cast<int>(obstacles.size()) > impl_->obstacle_config.max_count)
    throw std::invalid_argument("obstacles: " + std::to_string(obstacles.size()) + " obstacles, more than max_count " +
                                std::to_string(impl_->obstacle_config.max_count));
  std::vector<Impl::ObstacleSlot> slots;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < obstacles.size(); ++i)
  {
    const PrimitiveObstacle& obstacle = obstacles[i];
    const std::string error = checkObstacleSize(obstacle);
    if (!error.empty())
      throw std::invalid_argument("obstacles[" + std::to_string(i) + "]." + error);
    Impl::ObstacleSlot slot;
    slot.obstacle = obstacle;
    slot.pose = obstacle.pose;
    const Eigen::Vector3d& size = obstacle.size;
    switch (obstacle.shape)
    {
      case ObstacleShape::Sphere:
        slot.sphere = std::make_unique<fcl::Sphered>(size.x());
        slot.bound_radius = size.x();
        break;
      case ObstacleShape::Box:
        slot.box = std::make_unique<fcl::Boxd>(size.x(), size.y(), size.z());
        slot.bound_radius = 0.5 * size.norm();
        break;
      case ObstacleShape::Cylinder:
        slot.cylinder = std::make_unique<fcl::Cylinderd>(size.x(), size.y());
        slot.bound_radius = std::hypot(size.x(), 0.5 * size.y());
        break;
      case ObstacleShape::Cone:
        slot.cone = std::make_unique<fcl::Coned>(size.x(), size.y());
        slot.bound_radius = std::hypot(size.x(), 0.5 * size.y());
        break;
    }
    slots.push_back(std::move(slot));
    names.push_back(obstacle.id);
  }
  impl_->obstacles = std::move(slots);
  impl_->obstacle_names = std::move(names);
}

void SelfDistanceCalculator::setObstaclePose(std::size_t index, const Eigen::Isometry3d& pose)
{
  Impl::ObstacleSlot& slot = impl_->obstacles.at(index);
  slot.obstacle.pose = pose;
  slot.pose = pose;
}

std::size_t SelfDistanceCalculator::obstacleCount() const { return impl_->obstacles.size(); }

const PrimitiveObstacle& SelfDistanceCalculator::obstacle(std::size_t index) const { return impl_->obstacles.at(index).obstacle; }

void SelfDistanceCalculator::setObstacleCloud(std::shared_ptr<const ObstacleCloud> cloud) { impl_->cloud = std::move(cloud); }

const std::shared_ptr<const ObstacleCloud>& SelfDistanceCalculator::obstacleCloud() const { return impl_->cloud; }

const Zones& SelfDistanceCalculator::obstacleZones() const { return impl_->obstacle_config.zones; }


void SelfDistanceCalculator::compute(const KinematicState& state, SelfDistanceResult& result) const
{
  Impl& impl = *impl_;
  if (static_cast<int>(state.link_poses.size()) != impl.link_count)
    throw std::invalid_argument("SelfDistanceCalculator::compute: the state has " + std::to_string(state.link_poses.size()) +
                                " link poses, the model " + std::to_string(impl.link_count));
  ++impl.cycle;
  result.pairs.clear();
  result.coarse_evaluations = 0;
  result.fine_evaluations = 0;

  for (const Impl::SegmentSlots& segment : impl.segments)
    impl.pose(segment.coarse, state);

  Impl::Candidate best;
  best.distance = std::numeric_limits<double>::infinity();
  int best_pair = -1;
  Layer best_layer = Layer::Coarse;
  const double warning_zone = impl.zones.warning_zone;

  Impl::Candidate coarse;
  Impl::Candidate fine;
  Impl::Candidate fine_best;
  const int pair_count = static_cast<int>(impl.pairs.size());
  for (int k = 0; k < pair_count; ++k)
  {
    const SegmentPair& pair = impl.pairs[k];
    const Impl::SegmentSlots& seg_a = impl.segments[pair.a];
    const Impl::SegmentSlots& seg_b = impl.segments[pair.b];

    impl.evaluate(seg_a.coarse, seg_b.coarse, state, coarse, /*contact_geometry=*/false);
    ++result.coarse_evaluations;
    if (!(coarse.distance < warning_zone))
    {
      // Outside the warning zone: the coarse model answers for this pair (Section II).
      if (nearer(coarse.distance, best.distance))
      {
        best = coarse;
        best.primitive_a = -1;
        best.primitive_b = -1;
        best_pair = k;
        best_layer = Layer::Coarse;
      }
      continue;
    }

    // Inside the warning zone: the minimum over the fine x fine primitives.
    impl.poseFine(pair.a, state);
    impl.poseFine(pair.b, state);
    fine_best.distance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < seg_a.fine_count; ++i)
    {
      for (int j = 0; j < seg_b.fine_count; ++j)
      {
        impl.evaluate(seg_a.fine_begin + i, seg_b.fine_begin + j, state, fine);
        ++result.fine_evaluations;
        if (nearer(fine.distance, fine_best.distance))
        {
          fine_best = fine;
          fine_best.primitive_a = i;
          fine_best.primitive_b = j;
        }
      }
    }
    result.pairs.emplace_back();
    impl.fill(fine_best, k, Layer::Fine, state, result.pairs.back());
    if (nearer(fine_best.distance, best.distance))
    {
      best = fine_best;
      best_pair = k;
      best_layer = Layer::Fine;
    }
  }

  if (best_pair >= 0)
    impl.fill(best, best_pair, best_layer, state, result.minimum);
  else
    result.minimum = PairDistance();

  impl.computeObstacles(state, result);
  const Zone self_zone = impl.zones.classify(result.minimum.distance);
  const Zone obstacle_zone = result.obstacle_minimum.isObstaclePair()
                                 ? impl.obstacle_config.zones.classify(result.obstacle_minimum.distance)
                                 : Zone::Free;
  result.zone = std::max(self_zone, obstacle_zone);
  result.zone_from_obstacle = &zonePair(result, impl.zones, impl.obstacle_config.zones) == &result.obstacle_minimum;
}

const PairDistance& zonePair(const SelfDistanceResult& result, const Zones& zones, const Zones& obstacle_zones)
{
  if (!result.obstacle_minimum.isObstaclePair())
    return result.minimum;
  const Zone self_zone = zones.classify(result.minimum.distance);
  const Zone obstacle_zone = obstacle_zones.classify(result.obstacle_minimum.distance);
  if (obstacle_zone != self_zone)
    return obstacle_zone > self_zone ? result.obstacle_minimum : result.minimum;
  return nearer(result.obstacle_minimum.distance, result.minimum.distance) ? result.obstacle_minimum : result.minimum;
}

const std::string& pairNameB(const KinematicModel& model, const SelfDistanceResult& result, const PairDistance& pair)
{
  static const std::string cloud = kCloudObstacleName;
  static const std::string none;
  if (pair.obstacle == kCloudObstacle)
    return cloud;
  if (pair.obstacle >= 0)
    return static_cast<std::size_t>(pair.obstacle) < result.obstacle_names.size() ? result.obstacle_names[pair.obstacle]
                                                                                  : none;
  return pair.link_b >= 0 ? model.linkName(pair.link_b) : none;
}

void SelfDistanceCalculator::setZones(const Zones& zones)
{
  validateZones(zones, "zones");
  impl_->zones = zones;
}

const Zones& SelfDistanceCalculator::zones() const { return impl_->zones; }

}  // namespace self_collision_avoidance
