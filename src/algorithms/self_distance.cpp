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
#include <self_collision_avoidance/self_distance.h>

#include <self_collision_avoidance/segment_distance.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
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

  Zones zones;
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

  void fill(const Candidate& candidate, int pair_index, Layer layer, const KinematicState& state,
            PairDistance& out) const
  {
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

SelfDistanceCalculator::SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones)
  : impl_(std::make_unique<Impl>())
{
  validateZones(zones, "zones");
  impl_->zones = zones;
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
}

SelfDistanceCalculator::~SelfDistanceCalculator() = default;
SelfDistanceCalculator::SelfDistanceCalculator(SelfDistanceCalculator&&) noexcept = default;
SelfDistanceCalculator& SelfDistanceCalculator::operator=(SelfDistanceCalculator&&) noexcept = default;

SelfDistanceResult SelfDistanceCalculator::makeResult() const
{
  SelfDistanceResult result;
  result.pairs.reserve(impl_->pairs.size());
  return result;
}

namespace
{
// The ordering of the minimum: a distance that is not a number comes first, so that it becomes
// the minimum and its zone is red (Zones::classify): a failed narrow phase is never dropped as
// "far", and the avoidance refuses the result (no motion on an unknown distance).
bool nearer(double candidate, double best)
{
  if (std::isnan(candidate))
    return !std::isnan(best);
  return candidate < best;
}
}  // namespace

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
  result.zone = impl.zones.classify(result.minimum.distance);
}

void SelfDistanceCalculator::setZones(const Zones& zones)
{
  validateZones(zones, "zones");
  impl_->zones = zones;
}

const Zones& SelfDistanceCalculator::zones() const { return impl_->zones; }

}  // namespace self_collision_avoidance
