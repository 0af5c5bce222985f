/// @file
/// Internal helpers of the capsule fitting (src/fitting/*.cpp), shared between its files; not
/// part of the API (capsule_fit.h). Each group names the file that defines it.
#pragma once

#include <self_collision_avoidance/fitting/capsule_fit.h>

#include <Eigen/Core>

#include <random>
#include <utility>
#include <vector>

namespace self_collision_avoidance
{
namespace fitting_detail
{
constexpr double kPi = 3.14159265358979323846;
/// Points closer than this (m) are one point for the enclosing-ball algorithms: duplicates make
/// their small linear systems singular. Far below any feature of a robot link.
constexpr double kDuplicate = 1e-12;
/// Segments shorter than this (m) are written as spheres.
constexpr double kZeroLength = 1e-9;
/// Smallest radius a fitted primitive gets (m): a flat or one-dimensional point set has a
/// zero-radius enclosing capsule, which the config loader (rightly) refuses.
constexpr double kMinRadius = 1e-6;

using Vec3 = Eigen::Vector3d;
using Points = std::vector<Vec3>;

// ---------------------------------------------------------------------------------------------
// Primitives (primitives.cpp)

/// Two unit vectors completing `axis` (unit) to a right-handed orthonormal basis.
void orthonormalBasis(const Vec3& axis, Vec3& e1, Vec3& e2);
Primitive makeSphere(const Vec3& center, double radius);
/// A sphere where the segment is shorter than kZeroLength.
Primitive makeCapsule(const Vec3& a, const Vec3& b, double radius);
/// End a nearer the link origin (the joint, for a typical limb), as a human would write it.
Primitive oriented(Primitive p);
double capsuleVolume(double r, double length);
/// b - a of a capsule, zero for a sphere.
Vec3 primitiveAxis(const Primitive& p);
/// Grows the box [lo, hi] to contain the primitive.
void growBounds(const Primitive& p, Vec3& lo, Vec3& hi);
/// A uniform random point of the box [lo, hi].
Vec3 randomInBox(const Vec3& lo, const Vec3& hi, std::uniform_real_distribution<double>& unit, std::mt19937& rng);
/// Points on the surface of a primitive: rings along the segment and a spiral on each cap.
Points samplePrimitiveSurface(const Primitive& p, int count);

// ---------------------------------------------------------------------------------------------
// Enclosing balls (enclosing_balls.cpp)

/// A point with a radius: the fitter contains balls, so that a capsule (the hull of the balls at
/// its two ends) or a sphere can be contained exactly, not only points (radius 0).
struct Ball
{
  Vec3 c;
  double w;
};
using Balls = std::vector<Ball>;

Balls pointBalls(const Points& points);
Balls primitiveBalls(const Primitive& p);
/// Removes (near-)duplicate centres (keeping the largest radius) and shuffles deterministically
/// (Welzl's expected linear time assumes a random order; a fixed seed keeps the tool's output
/// reproducible).
Balls uniqueBalls(const Balls& input);
/// The centre of the smallest ball (circle in 2-D) enclosing balls of radii w: Welzl on the
/// centres is exact when every w is equal; otherwise the centre is improved by a pattern search
/// on max_i |c_i - x| + w_i, a convex function of x. Returns the centre and that radius.
/// Defined for D = 2 and 3.
template <int D>
std::pair<Eigen::Matrix<double, D, 1>, double> enclosingBall(const std::vector<Eigen::Matrix<double, D, 1>>& centers,
                                                             const std::vector<double>& w);
Primitive sphereAround(const Balls& balls);
/// Grows the radius until every ball is inside (guards the exact construction against rounding).
Primitive ensureContains(Primitive p, const Balls& balls);

// ---------------------------------------------------------------------------------------------
// Triangle meshes (triangle_mesh.cpp)

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose);
TriangleMesh boxMesh(const Vec3& size);
/// Cylinder along z, `n` segments around, vertices at `scale` * radius.
TriangleMesh cylinderMesh(double radius, double length, int n, double scale);
/// UV sphere, `n` segments around (n / 2 rings), vertices at `scale` * radius.
TriangleMesh sphereMesh(double radius, int n, double scale);
/// The scale that makes the UV sphere's vertex hull contain the sphere.
double sphereHullScale(int n);
/// Points spread over a surface (area-proportional), plus every vertex.
Points sampleSurface(const TriangleMesh& mesh, int count, std::mt19937& rng);
/// Inside test for a closed mesh (generalized winding number).
bool insideMesh(const TriangleMesh& mesh, const Vec3& p);
/// The eigenvectors of a covariance as columns, by decreasing variance.
Eigen::Matrix3d principalAxesOf(const Eigen::Matrix3d& covariance);

// ---------------------------------------------------------------------------------------------
// Shapes (shapes.cpp)

bool insideShape(const Shape& s, const Vec3& p);

// ---------------------------------------------------------------------------------------------
// Axis fit (axis_fit.cpp)

/// The smallest-volume capsule around balls over the candidate axes (see fitCapsule).
Primitive capsuleAround(const Balls& balls, const CapsuleFitOptions& options);
/// fitCapsule with the principal axes of `surface` (if it has triangles) and `extra_hints` as
/// candidate axes.
Primitive fitPoints(const Points& points, const TriangleMesh& surface, const std::vector<Vec3>& extra_hints,
                    bool refine, bool minimise_volume);

// ---------------------------------------------------------------------------------------------
// Robot level (pair_separation.cpp)

/// The range a search covers: the limits, [-pi, pi] where one is infinite (a continuous joint).
void dofRange(const Dof& dof, double& lo, double& hi);
/// Every DOF at the middle of its range, 0 (clamped into the limits) where the range is unbounded
/// or wider than max_mid_range.
Eigen::VectorXd middlePosture(const KinematicModel& model, double max_mid_range);
Eigen::VectorXd clampToLimits(const KinematicModel& model, Eigen::VectorXd q);
/// The distance of one pair's fine models (closed form over every primitive pair) at a state.
double fineDistance(const CapsuleModel& capsules, const SegmentPair& pair, const KinematicState& state);
/// The pairs of `checked` closer than `target` at posture q, closest first, each with what it
/// reaches on its own and what to change (RestBlocker).
std::vector<RestBlocker> restBlockers(const KinematicModel& model, const CapsuleModel& checked,
                                      const Eigen::VectorXd& q, double target, std::uint32_t seed);

}  // namespace fitting_detail
}  // namespace self_collision_avoidance
