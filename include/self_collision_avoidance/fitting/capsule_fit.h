/// @file
/// Fitting the two-layer capsule model of paper Section II to a robot's geometry: every segment
/// (link) gets one coarse primitive and up to ten fine primitives, each a sphere-swept line
/// (capsule) or a sphere that CONTAINS the link's geometry, so that a distance computed on the
/// model is never larger than the distance between the real bodies.
///
/// Geometry of a link: the URDF's <collision> elements (else its <visual> ones, see
/// collectGeometry): spheres, boxes, cylinders, triangle meshes. Per link:
/// - fine: a cylinder -> the capsule on its axis with its radius (the thinnest that contains it),
///   a sphere -> that sphere; a box or mesh -> its bounding capsule (a box: along its longest axis;
///   a mesh: the principal axes of its surface (PCA) and the frame axes as candidate axes, the
///   best refined by a local search; per axis the thinnest capsule that contains every vertex, see
///   fitCapsuleAlongAxis), or split into pieces each fitted the same way to its part of the
///   surface: slabs cut across that axis (fitSplit), strips side by side cut across its width
///   (the largest extent across the axis), or a grid of cells cut across the axis and the width
///   or across the width and the third direction (fitGrid): a single capsule covers a flat
///   shape's cross-section poorly, strips cover it tightly. Among the splits that do not grow the
///   coarse primitive by more than `coarse_tolerance`, the fewest pieces (up to `max_fine`) whose
///   union volume is within `fine_tolerance` of the smallest. Pieces are merged greedily (least
///   volume gain) while a link has more than `max_fine`.
/// - coarse: the fine primitive itself when there is one; else one capsule around the fine
///   primitives, so that coarse contains fine contains geometry, and the coarse distance is a lower
///   bound of the fine one (the warning-zone switch of Section II never misses a closer fine pair).
/// A sphere replaces a capsule wherever the bounding sphere is not larger.
///
/// Containment is exact by construction: a capsule is convex, so it contains a polyhedron when it
/// contains its vertices, the slab of a surface when it contains the vertices of the triangle
/// pieces clipped to the slab, and another capsule when it contains the two balls at its ends (the
/// fitter works on balls: points with a radius). Rounding is guarded by a final check that grows
/// the radius if a point is outside.
///
/// ROS-free (Eigen, urdfdom for reading the URDF's geometry, the core's kinematics and self
/// distance for the robot-level part). Meshes are read by a caller-supplied loader (the tool uses
/// assimp), so the core does not depend on a mesh library.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace urdf
{
class ModelInterface;
}

namespace self_collision_avoidance
{
// ---------------------------------------------------------------------------------------------
// Geometry

/// A triangle mesh: vertices (m) and triangles as vertex indices.
struct TriangleMesh
{
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
};

enum class ShapeType
{
  Sphere,
  Box,
  Cylinder,
  Mesh
};

/// One geometry element of a link (a URDF <collision> or <visual>).
struct Shape
{
  ShapeType type = ShapeType::Mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  double radius = 0.0;                                     ///< sphere, cylinder, m
  double length = 0.0;                                     ///< cylinder, along its z, m
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box edge lengths, m
  TriangleMesh mesh;   ///< Mesh: in the shape frame, URDF scale applied
  std::string source;  ///< for messages, e.g. "collision[1] mesh package://robot/meshes/arm.stl"
};

/// The surface of a shape as triangles in the link frame. Spheres and cylinders are tessellated
/// with `resolution` segments around, vertices on the true surface (so the triangles lie inside).
TriangleMesh shapeSurface(const Shape& shape, int resolution);
/// Points in the link frame whose convex hull contains the shape: box corners, mesh vertices, and
/// for spheres and cylinders the vertices of circumscribed polyhedra.
std::vector<Eigen::Vector3d> shapeHullPoints(const Shape& shape, int resolution);
/// Volume (m^3); for a mesh the enclosed volume, NaN when the mesh is not closed.
double shapeVolume(const Shape& shape);
/// Distance (m) from a point outside the shape's solid to it (0 inside sphere/box/cylinder; for a
/// mesh the distance to its surface).
double shapeDistance(const Shape& shape, const Eigen::Vector3d& point);
/// Enclosed volume of a closed triangle mesh (divergence theorem), NaN if it is not closed (every
/// edge shared by exactly two triangles).
double meshVolume(const TriangleMesh& mesh);
/// Merges vertices at the same position (within 1e-12 m) and drops triangles that collapse:
/// STL repeats every vertex per triangle. collectGeometry applies it to every mesh it reads.
TriangleMesh weldVertices(const TriangleMesh& mesh);
/// Area-weighted principal axes of a surface: columns sorted by decreasing variance.
Eigen::Matrix3d surfacePrincipalAxes(const TriangleMesh& surface);

// ---------------------------------------------------------------------------------------------
// Primitives

double primitiveVolume(const Primitive& primitive);
/// Signed distance of a point to the primitive's surface: < 0 inside.
double primitiveSignedDistance(const Primitive& primitive, const Eigen::Vector3d& point);
/// Minimum of primitiveSignedDistance over several primitives (< 0: inside their union).
double unionSignedDistance(const std::vector<Primitive>& primitives, const Eigen::Vector3d& point);

/// Options of the capsule fitting: sample counts, primitive limits, what to minimise.
struct CapsuleFitOptions
{
  /// Candidate axes besides the principal axes of the points and the frame axes (need not be
  /// unit vectors; zero vectors are ignored).
  std::vector<Eigen::Vector3d> axis_hints;
  /// Local search of the axis direction from the best candidate (pattern search on the sphere,
  /// step halved down to `axis_tolerance` rad).
  bool refine_axis = true;
  double axis_tolerance = 1e-4;
  /// Return the minimum bounding sphere where its volume is not larger than the capsule's.
  bool allow_sphere = true;
  /// false: per axis the smallest radius that contains the points (the thinnest capsule, no side
  /// protrusion; its end caps stand out by up to the radius beyond flat ends). true: the radius
  /// (>= that one) of the smallest volume, which trades a little side protrusion for shorter ends.
  bool minimise_volume = false;
};

/// The bounding capsule with axis direction `axis`: the axis line through the centre of the
/// smallest circle enclosing the points projected along `axis`, the radius r that circle's
/// radius (or, minimise_volume, the r >= it of the smallest volume), and the tightest end caps
/// for r: t1 = max(t_i - sqrt(r^2 - rho_i^2)), t0 = min(t_i + sqrt(r^2 - rho_i^2)), t the
/// coordinate along the axis, rho the distance from it (if t1 < t0 the result is a sphere).
/// Every point is inside. Throws std::invalid_argument on an empty point set.
Primitive fitCapsuleAlongAxis(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis,
                              bool minimise_volume = false);
/// The smallest-volume capsule over the candidate axes (and the refinement), or the bounding
/// sphere where that is smaller.
Primitive fitCapsule(const std::vector<Eigen::Vector3d>& points, const CapsuleFitOptions& options = {});
/// The same around primitives: the result contains every one of them (a capsule is the hull of
/// the balls at its ends, so containing those balls is containing it), exactly.
Primitive fitCapsuleAroundPrimitives(const std::vector<Primitive>& primitives,
                                     const CapsuleFitOptions& options = {});
/// The minimum enclosing sphere (Welzl's algorithm, move-to-front variant).
Primitive fitSphere(const std::vector<Eigen::Vector3d>& points);
/// The bounding primitive of a single shape: exact for a cylinder or sphere, the unsplit capsule
/// of a box (along its longest axis) or mesh (see the file comment).
Primitive primitiveFromShape(const Shape& shape, int resolution, bool minimise_volume = false);

/// The pieces of a surface between planes across `axis`: for each slab [cuts[i], cuts[i+1]] of
/// the coordinate t = axis . x (axis a unit vector, cuts increasing), the vertices of the
/// triangles clipped to it. Their convex hull contains the surface's part in the slab.
std::vector<std::vector<Eigen::Vector3d>> slabPoints(const TriangleMesh& surface, const Eigen::Vector3d& axis,
                                                     const std::vector<double>& cuts);

/// A surface split into `pieces` slabs along `axis`, one capsule (or sphere) per slab; the cut
/// positions start evenly spaced and are moved (coordinate descent) to lower the sum of the slab
/// volumes.
std::vector<Primitive> fitSplit(const TriangleMesh& surface, const Eigen::Vector3d& axis, int pieces,
                                std::vector<std::vector<Eigen::Vector3d>>* piece_points = nullptr,
                                bool minimise_volume = false);

/// The pieces of a surface in the cells of a grid of planes across two orthogonal axes u and v:
/// cell (i, j), index i * (cuts_v.size() - 1) + j, holds the vertices of the triangles clipped to
/// cuts_u[i] <= u . x <= cuts_u[i+1] and cuts_v[j] <= v . x <= cuts_v[j+1] (the outer cells
/// unbounded). A cell is a prism unbounded along u x v, so a line through a point of the solid
/// along that direction leaves the solid through the surface inside the same cell: the convex
/// hull of a cell's points contains the solid's part in it (for a closed surface).
std::vector<std::vector<Eigen::Vector3d>> gridPoints(const TriangleMesh& surface, const Eigen::Vector3d& u,
                                                     const std::vector<double>& cuts_u, const Eigen::Vector3d& v,
                                                     const std::vector<double>& cuts_v);
/// A surface split into nu x nv cells across u and v (evenly spaced cuts over its extent), one
/// capsule (or sphere) per non-empty cell: flat or wide shapes, whose cross-section across their
/// longest axis a single capsule covers poorly, as strips side by side.
std::vector<Primitive> fitGrid(const TriangleMesh& surface, const Eigen::Vector3d& u, int nu, const Eigen::Vector3d& v,
                               int nv, bool minimise_volume = false);

// ---------------------------------------------------------------------------------------------
// Fit of one link

/// How well primitives cover a link: volumes (m^3), protrusion and containment error (m).
struct FitMetrics
{
  double primitive_volume = 0.0;  ///< of the union of the primitives, m^3
  double geometry_volume = std::numeric_limits<double>::quiet_NaN();  ///< m^3, NaN: unknown
  /// How far the primitives stand out of the geometry: the largest distance from a point of the
  /// surface of their union to the geometry, m (sampled).
  double max_protrusion = 0.0;
  /// Largest distance of a sampled geometry point outside the primitives, m (0 when contained).
  double containment_error = 0.0;
  bool volume_estimated = false;  ///< volumes by Monte Carlo (several primitives or shapes)
  double volumeRatio() const { return primitive_volume / geometry_volume; }
};

/// Options of the fit of one link: the fine layer's primitive count and the split criteria.
struct LinkFitOptions
{
  int max_fine = 10;            ///< paper Section II: up to ten fine primitives
  /// The fewest pieces whose union volume is within this fraction of the smallest over 1..max_fine.
  double fine_tolerance = 0.05;
  /// A split is a candidate only if the capsule around its pieces (the coarse primitive must
  /// contain them) is at most this fraction larger than the shape's own bounding capsule.
  double coarse_tolerance = 0.25;
  int resolution = 64;           ///< tessellation of spheres and cylinders
  int volume_samples = 20000;    ///< Monte Carlo volume estimate
  int surface_samples = 400;     ///< per primitive, for the protrusion
  std::uint32_t seed = 1;        ///< of the Monte Carlo and surface sampling (deterministic)
  bool minimise_volume = false;  ///< see CapsuleFitOptions
};

/// The fitted primitives of one link (coarse and fine layers) and their metrics.
struct LinkFit
{
  Primitive coarse;
  std::vector<Primitive> fine;  ///< 1..max_fine; a single entry equal to coarse is "no fine model"
  FitMetrics coarse_metrics;
  FitMetrics fine_metrics;
};

/// Throws std::invalid_argument if `shapes` is empty.
LinkFit fitLink(const std::vector<Shape>& shapes, const LinkFitOptions& options);
FitMetrics evaluateFit(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes,
                       const LinkFitOptions& options);

// ---------------------------------------------------------------------------------------------
// Geometry of a URDF

/// Reads the mesh file a URDF names (package://, file:// or a path) in the file's own units.
/// Throws std::runtime_error with the reason (missing file, unsupported format, ...).
using MeshLoader = std::function<TriangleMesh(const std::string& filename)>;

/// A link's collision (or visual) geometry from the URDF, in the link frame.
struct LinkGeometry
{
  std::string link;
  std::vector<Shape> shapes;        ///< the elements that could be read
  bool from_visual = false;         ///< no <collision>: the <visual> elements were used
  bool ignored_visual = false;      ///< no <collision>, <visual> present but not used (see below)
  std::vector<std::string> errors;  ///< one message per element that could not be read
};

/// One entry per link of the URDF, in the order of `link_names` (links not in the URDF are
/// skipped). A link without any geometry has no shapes and no errors; a closed mesh is required
/// for its volume only (an open one is still fitted).
///
/// Geometry per link: its <collision> elements; without those its <visual> elements when the
/// URDF has no <collision> anywhere (a visual-only robot) or `per_link_visual_fallback`. In a URDF
/// that has collision geometry, a link without any is, by ROS convention, one that is not meant to
/// collide (e.g. the humanoid's shoulder-joint ball and neck, drawn but inside their neighbours),
/// so by default its visual is not used (ignored_visual).
std::vector<LinkGeometry> collectGeometry(const urdf::ModelInterface& urdf, const std::vector<std::string>& link_names,
                                          const MeshLoader& loader, bool per_link_visual_fallback = false);

// ---------------------------------------------------------------------------------------------
// Robot level: pairs, exclusions, rest posture, effectors

/// A capsule model with every segment pair checked except the adjacent ones (robot_config.h's
/// rule: the tree path between the links passes through no other link with a segment).
CapsuleModel makeCapsuleModel(const KinematicModel& model, const std::vector<Segment>& segments);

/// The DOFs on the tree path between two links: those that drive a joint between them (a mimic
/// joint counts for the DOF it follows), in increasing order. Only they change the links'
/// relative pose, so a pair's distance is a function of them alone.
std::vector<int> pathDofs(const KinematicModel& model, int link_a, int link_b);

/// Pairs of capsules.pairs whose relative pose no DOF changes (pathDofs is empty: every joint on
/// the tree path between the links is fixed): their distance is a constant of the design, and
/// the avoidance could not change it (J_p = 0 on them).
std::vector<SegmentPair> rigidPairs(const KinematicModel& model, const CapsuleModel& capsules);

/// A 2- or 3-axis joint built from single-axis joints (a shoulder of pitch, roll and yaw): joints
/// one after the other on a chain, each revolute, whose axes pass within a tolerance of one point
/// (at the middle posture), the bodies between them with no other movable joint. The links
/// between its axes are parts of the joint, not bodies of their own: what they carry moves with
/// one of its neighbours about that point. A movable joint in no such run is a group of its own.
struct JointGroup
{
  std::vector<int> joints;  ///< indices into KinematicModel::joints(), root first
  double spread = 0.0;      ///< m, the largest distance of an axis from the point nearest to all
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< that point, root frame, middle posture
};
/// The rigid body of each link: the link nearest the root reached through fixed joints only.
std::vector<int> rigidBodies(const KinematicModel& model);
/// Grouped from the root down: a joint joins the group of the movable joint above it if every
/// axis of the group then passes within `tolerance` of one point.
std::vector<JointGroup> jointGroups(const KinematicModel& model, double tolerance);
/// The movable joints (indices into joints()) on the tree path between two links, in increasing
/// order (a mimic joint included: it moves with the DOF it follows).
std::vector<int> pathJoints(const KinematicModel& model, int link_a, int link_b);
/// The group of 2 or more joints that holds every one of `path_joints` (neighbours along a
/// chain: one multi-axis joint between them), -1 if none does or the list is empty.
int neighbourGroup(const std::vector<JointGroup>& groups, const std::vector<int>& path_joints);

/// The separation search of a pair (separatePair): its path DOFs only, the others at any value.
struct SeparationOptions
{
  /// Up to this many path DOFs: a grid over their limits (a continuous joint: one turn); more:
  /// `samples` random points of them.
  int max_grid_dofs = 4;
  int grid_budget = 4096;  ///< grid points per pair at most (per DOF at least 3, at most 64)
  int samples = 2000;      ///< random points of the path DOFs of a pair with more than max_grid_dofs
  std::uint32_t seed = 1;  ///< of those points (mixed with the pair's links: independent of the order)
  int ascent_starts = 4;   ///< the best grid or random points the local ascent starts from
  double tolerance = 1e-3; ///< rad or m: the coordinate ascent's smallest step
};

/// The largest distance of a pair's fine models found over its path DOFs.
struct PairSeparation
{
  SegmentPair pair{-1, -1};
  std::vector<int> dofs;               ///< pathDofs
  std::vector<std::string> dof_names;  ///< the same by name
  /// m: the largest fine distance found (< 0: the models overlap in every posture searched); the
  /// search stops once it reaches its `stop_at`, so a larger value is not searched for. Rigid
  /// (no path DOF): the constant distance.
  double max_distance = 0.0;
  Eigen::VectorXd q;     ///< a joint vector where max_distance is reached
  bool sampled = false;  ///< random points (more than max_grid_dofs path DOFs), not a grid
  int evaluations = 0;   ///< distance evaluations
};
/// Grid (or random points) over the pair's path DOFs, then a coordinate ascent from the best
/// `ascent_starts` points, step from the grid spacing halved down to `tolerance`, each DOF
/// clamped into its limits. Deterministic. Stops as soon as a distance >= stop_at is found.
PairSeparation separatePair(const KinematicModel& model, const CapsuleModel& capsules, const SegmentPair& pair,
                            double stop_at, const SeparationOptions& options = {});

/// A pair of links with one joint group between them (neighbourGroup).
struct NeighbourPair
{
  SegmentPair pair{-1, -1};
  std::vector<std::string> joints;  ///< the movable joints between them (pathJoints)
  double spread = 0.0;              ///< m, JointGroup::spread
  double min_distance = 0.0;        ///< m, the smallest over its path DOFs (for the report)
};

/// The pairs of a fitted model: every pair of makeCapsuleModel's is checked except
/// - rigid: no path DOF (rigidPairs);
/// - neighbours: every movable joint on the tree path between the links is in one joint group
///   of 2 or 3 axes (jointGroups, the axes within `group_tolerance`, the yellow zone, of one
///   point; links on fixed joints are one rigid body): they meet at that joint by construction,
///   like adjacent links, whichever parts of the joint carry geometry;
/// - inseparable: the separation search over its path DOFs finds no posture where the fine
///   models are as far apart as the yellow zone; no motion takes the pair out of it, so the
///   avoidance would hold it in the yellow zone for good (in contact throughout when the
///   largest distance is <= 0).
/// A pair is never excluded because it is never seen close: only the largest distance decides.
struct FittedPairs
{
  CapsuleModel checked;                     ///< the segments; pairs: the checked ones
  std::vector<SegmentPair> adjacent;        ///< makeCapsuleModel's exclusions (the loader's too)
  std::vector<PairSeparation> rigid;        ///< max_distance: the constant distance
  std::vector<NeighbourPair> neighbours;    ///< one joint group between them: excluded
  std::vector<PairSeparation> inseparable;  ///< max_distance < yellow_zone: excluded
  SeparationOptions search;                 ///< the search's settings
  double yellow_zone = 0.0;                 ///< m, the threshold of the inseparable rule
  double group_tolerance = 0.0;             ///< m, jointGroups' tolerance
  int searched = 0;                         ///< non-rigid pairs searched
  int sampled = 0;                          ///< of them by random points (more than max_grid_dofs)
};
FittedPairs choosePairs(const KinematicModel& model, const std::vector<Segment>& segments, const Zones& zones,
                        const SeparationOptions& options);
/// The same with the default search, `samples` random points and `seed` for the pairs with more
/// than SeparationOptions::max_grid_dofs path DOFs.
FittedPairs choosePairs(const KinematicModel& model, const std::vector<Segment>& segments, const Zones& zones,
                        int samples, std::uint32_t seed);

/// The rest posture: every DOF at the middle of its range (the joint-limit-avoiding centre of
/// eq. 4; 0 clamped into the limits where a range is unbounded or wider than `max_mid_range`),
/// then, while the smallest pair is closer than yellow_zone + margin, moved by the virtual-force
/// map of eq. 9 (dq = J_p^T n * step, the step that would close the gap to first order, at most
/// `max_step` rad or m per DOF, clamped into the limits); if that does not get clear, random
/// postures around the middle are tried and the clear one nearest to it is taken.
struct RestPostureOptions
{
  double margin = 0.01;         ///< m beyond the yellow zone
  double max_mid_range = 10.0;  ///< rad or m: a wider range (walking DOFs) rests at 0
  double max_step = 0.1;        ///< per iteration and DOF
  int max_iterations = 300;
  int random_trials = 2000;
  std::uint32_t seed = 1;
  /// Per DOF, true for those the search may move (the commanded ones); the others rest at zero
  /// clamped into their limits, the URDF's nominal stance (legs stand straight). Empty: all.
  std::vector<bool> movable;
};
/// A pair that keeps the rest posture from being clear: closer than yellow_zone + margin at the
/// best posture found, what it can reach on its own, and what to change.
struct RestBlocker
{
  SegmentPair pair{-1, -1};
  std::string name;       ///< "[link_a, link_b]"
  double distance = 0.0;  ///< m, at the posture found
  /// m: the largest distance over its own path DOFs (separatePair, stopped at yellow + margin)
  double reachable = 0.0;
  std::vector<std::string> dofs;      ///< its path DOFs
  /// Of those, the ones at a joint limit: where it is farthest apart if that is short of
  /// yellow_zone + margin, else at the posture found.
  std::vector<std::string> at_limit;
  std::string advice;                 ///< what to change, one sentence
};
/// The rest posture found by the fitting: the posture, its smallest distance (m) and that pair.
struct RestPostureResult
{
  Eigen::VectorXd q;
  double min_distance = 0.0;  ///< of the final posture (inf: no pairs)
  std::string closest_pair;   ///< "link_a - link_b"
  bool clear = false;         ///< min_distance >= yellow_zone + margin
  int iterations = 0;
  std::string method;         ///< how it was found (for the report)
  /// Not clear: every checked pair closer than yellow_zone + margin at q, closest first.
  std::vector<RestBlocker> blockers;
};
RestPostureResult findRestPosture(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                                  const RestPostureOptions& options);

/// The trunk: the link whose two largest branches with movable joints that are not legs
/// (LegTest) hold the most DOFs along their longest chains (the arms meet there; deeper wins a
/// tie); -1 if there is none. The arm effectors: the leaf links (or the hands, fingerLinks) of the
/// two branches from the trunk that are not legs with the most DOFs (ties: the longer chain), named left_arm /
/// right_arm by the sign of their y coordinate in the trunk frame at the middle posture.
int findTrunkLink(const KinematicModel& model);
std::vector<Effector> findArmEffectors(const KinematicModel& model, const Eigen::VectorXd& posture);
/// The fingers of a hand: every link below `hand` when at least two branches with movable joints
/// leave it (the chain splits into fingers there); empty otherwise. Arm effectors stop at the
/// first such link of their chain, and the fitter merges the fingers into the hand's segment.
std::vector<int> fingerLinks(const KinematicModel& model, int hand);
/// Effectors on the given frames, named as above; throws std::invalid_argument for an unknown link.
std::vector<Effector> namedEffectors(const KinematicModel& model, const std::vector<std::string>& frames,
                                     const Eigen::VectorXd& posture);
/// Which links hang on a leg: a link whose subtree reaches below half-way from the first
/// branching of the movable tree (a pelvis) down to the lowest link, at `posture` (empty: the
/// zero posture clamped into the limits).
class LegTest
{
public:
  LegTest(const KinematicModel& model, const Eigen::VectorXd& posture);
  bool isLeg(int link) const;

private:
  double lowestBelow(int link) const;
  const KinematicModel& model_;
  std::vector<std::vector<int>> children_;
  std::vector<double> z_;
  double level_ = 0.0;
};

/// The DOFs the motion control commands (motion_control.commanded_joints): the paper's
/// whole-body model, every DOF that moves an effector plus the head and other branches above the
/// legs. Measured only: the legs (branches reaching more than half-way from the base down to the
/// lowest link at the zero posture, LegTest) and the fingers (DOFs beyond an effector's link).
std::vector<bool> commandedDofs(const KinematicModel& model, const std::vector<Effector>& effectors);
/// Links of the trunk: the trunk link and the links on its path to the root (they get the
/// larger fine budget, paper Section II: "up to 10 primitives in case of the upper body").
std::vector<int> trunkChain(const KinematicModel& model);

}  // namespace self_collision_avoidance
