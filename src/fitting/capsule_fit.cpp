// Fitting capsule models to link geometry (see capsule_fit.h for what and why).
#include <self_collision_avoidance/fitting/capsule_fit.h>

#include <self_collision_avoidance/self_distance.h>

#include <urdf_model/model.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <list>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

namespace self_collision_avoidance
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
// Points closer than this (m) are one point for the enclosing-ball algorithms: duplicates make
// their small linear systems singular. Far below any feature of a robot link.
constexpr double kDuplicate = 1e-12;
// Segments shorter than this (m) are written as spheres.
constexpr double kZeroLength = 1e-9;
// Smallest radius a fitted primitive gets (m): a flat or one-dimensional point set has a
// zero-radius enclosing capsule, which the config loader (rightly) refuses.
constexpr double kMinRadius = 1e-6;

using Vec3 = Eigen::Vector3d;
using Points = std::vector<Vec3>;

// ---------------------------------------------------------------------------------------------
// Smallest enclosing ball in D dimensions: Welzl's algorithm in the move-to-front form of
// Gaertner ("Fast and robust smallest enclosing balls", ESA 1999). The recursion is at most
// D + 1 deep, the work expected linear in the number of points.
template <int D>
class MinBall
{
public:
  using Vec = Eigen::Matrix<double, D, 1>;

  explicit MinBall(const std::vector<Vec>& points) : points_(points)
  {
    for (int i = 0; i < static_cast<int>(points_.size()); ++i)
      order_.push_back(i);
    support_count_ = 0;
    moveToFront(order_.end());
    // Rounding inside the small linear systems can leave a point a hair outside: the radius is
    // the true maximum distance from the centre, so containment is exact.
    double r2 = 0.0;
    for (const Vec& p : points_)
      r2 = std::max(r2, (p - center_).squaredNorm());
    radius_ = std::sqrt(r2);
  }
  const Vec& center() const { return center_; }
  double radius() const { return radius_; }

private:
  bool contains(const Vec& p) const
  {
    return squared_radius_ >= 0.0 && (p - center_).squaredNorm() <= squared_radius_ * (1.0 + 1e-12) + 1e-30;
  }

  // The smallest ball with every support point on its boundary: its centre lies in their affine
  // hull, c = p0 + A l with A = [p_j - p0], and |c - p_j| = |c - p0| gives (A^T A) l = |A_j|^2 / 2.
  void ballOfSupport()
  {
    if (support_count_ == 0)
    {
      center_.setZero();
      squared_radius_ = -1.0;
      return;
    }
    const Vec p0 = support_[0];
    const int k = support_count_ - 1;
    if (k == 0)
    {
      center_ = p0;
      squared_radius_ = 0.0;
      return;
    }
    Eigen::Matrix<double, D, Eigen::Dynamic> A(D, k);
    Eigen::VectorXd b(k);
    for (int j = 0; j < k; ++j)
    {
      A.col(j) = support_[j + 1] - p0;
      b[j] = 0.5 * A.col(j).squaredNorm();
    }
    const Eigen::MatrixXd M = A.transpose() * A;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    // An affinely dependent support (rounding) has no circumsphere; the pseudo-solution of the
    // rank-deficient system is still a ball through the independent points, and the final radius
    // is recomputed from the data anyway.
    const Eigen::VectorXd l = lu.rank() == k ? Eigen::VectorXd(lu.solve(b))
                                             : Eigen::VectorXd(M.completeOrthogonalDecomposition().solve(b));
    center_ = p0 + A * l;
    squared_radius_ = (center_ - p0).squaredNorm();
  }

  void moveToFront(std::list<int>::iterator end)
  {
    ballOfSupport();
    if (support_count_ == D + 1)
      return;
    for (auto it = order_.begin(); it != end;)
    {
      const auto next = std::next(it);
      if (!contains(points_[*it]))
      {
        support_[support_count_++] = points_[*it];
        moveToFront(it);
        --support_count_;
        order_.splice(order_.begin(), order_, it);
      }
      it = next;
    }
  }

  const std::vector<Vec>& points_;
  std::list<int> order_;
  Vec support_[D + 1];
  int support_count_ = 0;
  Vec center_ = Vec::Zero();
  double squared_radius_ = -1.0;
  double radius_ = 0.0;
};

// A point with a radius: the fitter contains balls, so that a capsule (the hull of the balls at
// its two ends) or a sphere can be contained exactly, not only points (radius 0).
struct Ball
{
  Vec3 c;
  double w;
};
using Balls = std::vector<Ball>;

Balls pointBalls(const Points& points)
{
  Balls balls;
  balls.reserve(points.size());
  for (const Vec3& p : points)
    balls.push_back({p, 0.0});
  return balls;
}

Balls primitiveBalls(const Primitive& p)
{
  if (p.is_sphere)
    return {{p.a, p.radius}};
  return {{p.a, p.radius}, {p.b, p.radius}};
}

// Removes (near-)duplicate centres (keeping the largest radius) and shuffles deterministically
// (Welzl's expected linear time assumes a random order; a fixed seed keeps the tool's output
// reproducible).
Balls uniqueBalls(const Balls& input)
{
  Balls balls = input;
  std::sort(balls.begin(), balls.end(), [](const Ball& a, const Ball& b) {
    return std::lexicographical_compare(a.c.data(), a.c.data() + 3, b.c.data(), b.c.data() + 3);
  });
  Balls unique;
  for (const Ball& b : balls)
  {
    if (!unique.empty() && (b.c - unique.back().c).norm() <= kDuplicate)
      unique.back().w = std::max(unique.back().w, b.w);
    else
      unique.push_back(b);
  }
  std::mt19937 rng(12345);
  std::shuffle(unique.begin(), unique.end(), rng);
  return unique;
}

// The centre of the smallest ball (circle in 2-D) enclosing balls of radii w: Welzl on the
// centres is exact when every w is equal; otherwise the centre is improved by a pattern search
// on max_i |c_i - x| + w_i, a convex function of x. Returns the centre and that radius.
template <int D>
std::pair<Eigen::Matrix<double, D, 1>, double> enclosingBall(const std::vector<Eigen::Matrix<double, D, 1>>& centers,
                                                             const std::vector<double>& w)
{
  using Vec = Eigen::Matrix<double, D, 1>;
  const MinBall<D> ball(centers);
  Vec x = ball.center();
  auto radius = [&](const Vec& y) {
    double r = 0.0;
    for (std::size_t i = 0; i < centers.size(); ++i)
      r = std::max(r, (centers[i] - y).norm() + w[i]);
    return r;
  };
  double best = radius(x);
  const bool uniform = std::all_of(w.begin(), w.end(), [&](double v) { return v == w.front(); });
  if (!uniform)
  {
    // Directions: the coordinate axes and the diagonals of the unit cube, both signs.
    std::vector<Vec> directions;
    for (int k = 0; k < D; ++k)
    {
      Vec e = Vec::Zero();
      e[k] = 1.0;
      directions.push_back(e);
      directions.push_back(-e);
    }
    for (int mask = 0; mask < (1 << D); ++mask)
    {
      Vec e;
      for (int k = 0; k < D; ++k)
        e[k] = (mask & (1 << k)) ? 1.0 : -1.0;
      directions.push_back(e.normalized());
    }
    double step = 0.25 * std::max(best, 1e-6);
    while (step > 1e-10)
    {
      bool improved = false;
      for (const Vec& d : directions)
      {
        const double r = radius(x + step * d);
        if (r < best - 1e-15)
        {
          best = r;
          x += step * d;
          improved = true;
          break;
        }
      }
      if (!improved)
        step *= 0.5;
    }
  }
  return {x, best};
}

// Two unit vectors completing `axis` (unit) to a right-handed orthonormal basis.
void orthonormalBasis(const Vec3& axis, Vec3& e1, Vec3& e2)
{
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = axis.cross(helper).normalized();
  e2 = axis.cross(e1);
}

Primitive makeSphere(const Vec3& center, double radius)
{
  Primitive p;
  p.is_sphere = true;
  p.a = p.b = center;
  p.radius = std::max(radius, kMinRadius);
  return p;
}

Primitive makeCapsule(const Vec3& a, const Vec3& b, double radius)
{
  if ((b - a).norm() < kZeroLength)
    return makeSphere(0.5 * (a + b), radius);
  Primitive p;
  p.is_sphere = false;
  p.a = a;
  p.b = b;
  p.radius = std::max(radius, kMinRadius);
  return p;
}

// End a nearer the link origin (the joint, for a typical limb), as a human would write it.
Primitive oriented(Primitive p)
{
  if (!p.is_sphere && p.b.norm() < p.a.norm())
    std::swap(p.a, p.b);
  return p;
}

// The projection of the balls along one axis, shared by every radius tried.
struct AxisProjection
{
  Vec3 axis, e1, e2;
  Eigen::Vector2d center2;  // centre of the axis line in (e1, e2)
  double min_radius = 0.0;  // max_i rho_i + w_i
  std::vector<double> t, rho, w;
  double t_min = 0.0, t_max = 0.0;
};

AxisProjection project(const Balls& balls, const Vec3& axis_in)
{
  AxisProjection pr;
  pr.axis = axis_in.normalized();
  orthonormalBasis(pr.axis, pr.e1, pr.e2);
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(balls.size());
  pr.t.reserve(balls.size());
  pr.w.reserve(balls.size());
  for (const Ball& b : balls)
  {
    planar.emplace_back(b.c.dot(pr.e1), b.c.dot(pr.e2));
    pr.t.push_back(b.c.dot(pr.axis));
    pr.w.push_back(b.w);
  }
  pr.center2 = enclosingBall<2>(planar, pr.w).first;
  pr.rho.reserve(balls.size());
  double rmax = 0.0;
  for (std::size_t i = 0; i < planar.size(); ++i)
  {
    pr.rho.push_back((planar[i] - pr.center2).norm());
    rmax = std::max(rmax, pr.rho.back() + pr.w[i]);
  }
  pr.min_radius = rmax;
  pr.t_min = std::numeric_limits<double>::infinity();
  pr.t_max = -pr.t_min;
  for (std::size_t i = 0; i < pr.t.size(); ++i)
  {
    pr.t_min = std::min(pr.t_min, pr.t[i] - pr.w[i]);
    pr.t_max = std::max(pr.t_max, pr.t[i] + pr.w[i]);
  }
  return pr;
}

// The tightest end caps for radius r >= min_radius (see fitCapsuleAlongAxis): ball i is inside
// when its centre is within r - w_i of the segment.
void endCaps(const AxisProjection& pr, double r, double& t0, double& t1)
{
  t0 = std::numeric_limits<double>::infinity();
  t1 = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pr.t.size(); ++i)
  {
    const double reach = r - pr.w[i];
    const double s = std::sqrt(std::max(0.0, reach * reach - pr.rho[i] * pr.rho[i]));
    t1 = std::max(t1, pr.t[i] - s);
    t0 = std::min(t0, pr.t[i] + s);
  }
}

double capsuleVolume(double r, double length) { return kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r; }

double volumeAtRadius(const AxisProjection& pr, double r)
{
  double t0, t1;
  endCaps(pr, r, t0, t1);
  return capsuleVolume(r, std::max(0.0, t1 - t0));
}

Primitive capsuleAtRadius(const AxisProjection& pr, double r)
{
  double t0, t1;
  endCaps(pr, r, t0, t1);
  const Vec3 base = pr.center2.x() * pr.e1 + pr.center2.y() * pr.e2;
  if (t1 <= t0)  // every ball within reach of one point of the axis: a sphere (see the header)
    return makeSphere(base + 0.5 * (t0 + t1) * pr.axis, r);
  return makeCapsule(base + t0 * pr.axis, base + t1 * pr.axis, r);
}

// radius_search false: the smallest radius that contains the balls (the rule: the
// thinnest capsule, no side protrusion). true: the radius >= that minimising the volume.
Primitive fitAlongProjection(const AxisProjection& pr, double* volume, bool radius_search)
{
  const double r_min = std::max(pr.min_radius, kMinRadius);
  if (!radius_search)
  {
    if (volume)
      *volume = volumeAtRadius(pr, r_min);
    return capsuleAtRadius(pr, r_min);
  }
  // The radius at which the segment length reaches zero: t1 - t0 decreases with r, and at
  // r = r_min + span (span the extent of the balls along the axis) every s_i >= span.
  const double span = pr.t_max - pr.t_min;
  double lo = r_min, hi = r_min + span + kMinRadius;
  {
    double t0, t1;
    endCaps(pr, lo, t0, t1);
    if (t1 - t0 <= 0.0)
      hi = lo;
  }
  for (int it = 0; it < 60 && hi - lo > 1e-12; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    double t0, t1;
    endCaps(pr, mid, t0, t1);
    (t1 - t0 > 0.0 ? lo : hi) = mid;
  }
  const double r_sphere = hi;
  // The volume over [r_min, r_sphere] need not be unimodal: a coarse grid, then a golden-section
  // search in the bracket of the best grid point.
  constexpr int kGrid = 24;
  double best_r = r_min, best_v = volumeAtRadius(pr, r_min);
  int best_k = 0;
  for (int k = 1; k <= kGrid; ++k)
  {
    const double r = r_min + (r_sphere - r_min) * k / kGrid;
    const double v = volumeAtRadius(pr, r);
    if (v < best_v)
    {
      best_v = v;
      best_r = r;
      best_k = k;
    }
  }
  if (r_sphere > r_min)
  {
    double a = r_min + (r_sphere - r_min) * std::max(0, best_k - 1) / kGrid;
    double b = r_min + (r_sphere - r_min) * std::min(kGrid, best_k + 1) / kGrid;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = volumeAtRadius(pr, c), fd = volumeAtRadius(pr, d);
    for (int it = 0; it < 60 && b - a > 1e-10; ++it)
    {
      if (fc < fd)
      {
        b = d;
        d = c;
        fd = fc;
        c = b - g * (b - a);
        fc = volumeAtRadius(pr, c);
      }
      else
      {
        a = c;
        c = d;
        fc = fd;
        d = a + g * (b - a);
        fd = volumeAtRadius(pr, d);
      }
    }
    const double r = 0.5 * (a + b);
    const double v = volumeAtRadius(pr, r);
    if (v < best_v)
    {
      best_v = v;
      best_r = r;
    }
  }
  if (volume)
    *volume = best_v;
  return capsuleAtRadius(pr, best_r);
}

// Grows the radius until every ball is inside (guards the exact construction against rounding).
Primitive ensureContains(Primitive p, const Balls& balls)
{
  double worst = 0.0;
  for (const Ball& b : balls)
    worst = std::max(worst, primitiveSignedDistance(p, b.c) + b.w);
  if (worst > 0.0)
    p.radius += worst + 1e-12;
  return p;
}

Primitive sphereAround(const Balls& balls)
{
  std::vector<Vec3> centers;
  std::vector<double> w;
  for (const Ball& b : balls)
  {
    centers.push_back(b.c);
    w.push_back(b.w);
  }
  const auto ball = enclosingBall<3>(centers, w);
  return makeSphere(ball.first, ball.second);
}

Primitive capsuleAround(const Balls& balls_in, const CapsuleFitOptions& options);

// Principal axes of a point cloud (columns, decreasing variance).
Eigen::Matrix3d pointPrincipalAxes(const Balls& balls)
{
  Vec3 mean = Vec3::Zero();
  for (const Ball& b : balls)
    mean += b.c;
  mean /= static_cast<double>(balls.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Ball& b : balls)
    cov += (b.c - mean) * (b.c - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k)
    axes.col(k) = eig.eigenvectors().col(2 - k);
  return axes;
}

// ---------------------------------------------------------------------------------------------
// Shapes

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  // Voronoi-region walk over vertices, edges and face (Ericson 2005, Section 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
    return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
    return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose)
{
  TriangleMesh out = mesh;
  for (Vec3& v : out.vertices)
    v = pose * v;
  return out;
}

TriangleMesh boxMesh(const Vec3& size)
{
  TriangleMesh m;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
  {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

// Cylinder along z, `n` segments around, vertices at `scale` * radius.
TriangleMesh cylinderMesh(double radius, double length, int n, double scale)
{
  TriangleMesh m;
  const double h = 0.5 * length;
  for (int i = 0; i < n; ++i)
  {
    const double a = 2.0 * kPi * i / n;
    m.vertices.emplace_back(scale * radius * std::cos(a), scale * radius * std::sin(a), -h);
    m.vertices.emplace_back(scale * radius * std::cos(a), scale * radius * std::sin(a), h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h);
  const int top = bottom + 1;
  m.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    m.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(bottom, 2 * j, 2 * i);
    m.triangles.emplace_back(top, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

// UV sphere, `n` segments around (n / 2 rings), vertices at `scale` * radius.
TriangleMesh sphereMesh(double radius, int n, double scale)
{
  TriangleMesh m;
  const int rings = std::max(2, n / 2);
  const double r = scale * radius;
  m.vertices.emplace_back(0, 0, -r);
  for (int k = 1; k < rings; ++k)
  {
    const double theta = kPi * k / rings - kPi / 2.0;
    for (int i = 0; i < n; ++i)
    {
      const double phi = 2.0 * kPi * i / n;
      m.vertices.emplace_back(r * std::cos(theta) * std::cos(phi), r * std::cos(theta) * std::sin(phi),
                              r * std::sin(theta));
    }
  }
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, r);
  auto idx = [&](int ring, int i) { return 1 + (ring - 1) * n + (i % n); };
  for (int i = 0; i < n; ++i)
  {
    m.triangles.emplace_back(0, idx(1, i + 1), idx(1, i));
    m.triangles.emplace_back(north, idx(rings - 1, i), idx(rings - 1, i + 1));
    for (int k = 1; k + 1 < rings; ++k)
    {
      m.triangles.emplace_back(idx(k, i), idx(k, i + 1), idx(k + 1, i + 1));
      m.triangles.emplace_back(idx(k, i), idx(k + 1, i + 1), idx(k + 1, i));
    }
  }
  return m;
}

// The scale that makes the UV sphere's vertex hull contain the sphere. The hull of points on the
// unit sphere contains the ball of radius min_n max_v n.v = cos(covering angle); the covering
// angle of the UV grid is at most half the diagonal of its widest cell (at the equator).
double sphereHullScale(int n)
{
  const int rings = std::max(2, n / 2);
  const double dtheta = kPi / rings, dphi = 2.0 * kPi / n;
  return 1.0 / std::cos(0.5 * std::hypot(dtheta, dphi));
}

// Uniform random point on a triangle.
Vec3 randomOnTriangle(const Vec3& a, const Vec3& b, const Vec3& c, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double s = u(rng), t = u(rng);
  if (s + t > 1.0)
  {
    s = 1.0 - s;
    t = 1.0 - t;
  }
  return a + s * (b - a) + t * (c - a);
}

// Points spread over a surface (area-proportional), plus every vertex.
Points sampleSurface(const TriangleMesh& mesh, int count, std::mt19937& rng)
{
  Points out = mesh.vertices;
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
  {
    total += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    cumulative.push_back(total);
  }
  if (total <= 0.0)
    return out;
  std::uniform_real_distribution<double> u(0.0, total);
  for (int k = 0; k < count; ++k)
  {
    const std::size_t i = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng)) - cumulative.begin();
    const Eigen::Vector3i& t = mesh.triangles[std::min(i, mesh.triangles.size() - 1)];
    out.push_back(randomOnTriangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], rng));
  }
  return out;
}

// Points on the surface of a primitive: rings along the segment and a spiral on each cap.
Points samplePrimitiveSurface(const Primitive& p, int count)
{
  Points out;
  const Vec3 axis = p.is_sphere ? Vec3::UnitZ() : Vec3((p.b - p.a).normalized());
  Vec3 e1, e2;
  orthonormalBasis(axis, e1, e2);
  const double length = p.is_sphere ? 0.0 : (p.b - p.a).norm();
  const double cap_area = 4.0 * kPi * p.radius * p.radius;
  const double side_area = 2.0 * kPi * p.radius * length;
  const int cap_count = std::max(20, static_cast<int>(count * cap_area / (cap_area + side_area)));
  const int side_count = std::max(0, count - cap_count);
  // Fibonacci spiral on the full sphere: the lower half goes to end a, the upper to end b.
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < cap_count; ++k)
  {
    const double z = 1.0 - 2.0 * (k + 0.5) / cap_count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 d = r * std::cos(golden * k) * e1 + r * std::sin(golden * k) * e2 + z * axis;
    out.push_back((z >= 0.0 ? p.b : p.a) + p.radius * d);
  }
  if (side_count > 0 && length > 0.0)
  {
    const int around = std::max(8, static_cast<int>(std::sqrt(side_count * 2.0 * kPi * p.radius / length)));
    const int along = std::max(2, side_count / around);
    for (int j = 0; j < along; ++j)
    {
      const Vec3 c = p.a + (p.b - p.a) * (j + 0.5) / along;
      for (int i = 0; i < around; ++i)
      {
        const double a = 2.0 * kPi * (i + 0.5 * (j % 2)) / around;
        out.push_back(c + p.radius * (std::cos(a) * e1 + std::sin(a) * e2));
      }
    }
  }
  return out;
}

// Inside test for a closed mesh: the generalized winding number (sum of the solid angles of the
// triangles, Van Oosterom & Strackee 1983) is 1 inside and 0 outside.
bool insideMesh(const TriangleMesh& mesh, const Vec3& p)
{
  double omega = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
  {
    const Vec3 a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return std::abs(omega) > 2.0 * kPi;  // |winding| > 1/2
}

bool insideShape(const Shape& s, const Vec3& p)
{
  const Vec3 q = s.pose.inverse() * p;
  switch (s.type)
  {
    case ShapeType::Sphere:
      return q.norm() <= s.radius;
    case ShapeType::Box:
      return (q.cwiseAbs() - 0.5 * s.size).maxCoeff() <= 0.0;
    case ShapeType::Cylinder:
      return std::hypot(q.x(), q.y()) <= s.radius && std::abs(q.z()) <= 0.5 * s.length;
    case ShapeType::Mesh:
      return insideMesh(s.mesh, q);
  }
  return false;
}

Vec3 primitiveAxis(const Primitive& p) { return p.is_sphere ? Vec3::Zero() : Vec3(p.b - p.a); }

Primitive fitPoints(const Points& points, const TriangleMesh& surface, const std::vector<Vec3>& extra_hints, bool refine,
                    bool minimise_volume)
{
  CapsuleFitOptions options;
  options.refine_axis = refine;
  options.minimise_volume = minimise_volume;
  if (!surface.triangles.empty())
  {
    const Eigen::Matrix3d axes = surfacePrincipalAxes(surface);
    for (int k = 0; k < 3; ++k)
      options.axis_hints.push_back(axes.col(k));
  }
  for (const Vec3& h : extra_hints)
    options.axis_hints.push_back(h);
  return fitCapsule(points, options);
}

}  // namespace

// =============================================================================================
// Geometry

TriangleMesh shapeSurface(const Shape& shape, int resolution)
{
  const int n = std::max(8, resolution);
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return transformed(sphereMesh(shape.radius, n, 1.0), shape.pose);
    case ShapeType::Box:
      return transformed(boxMesh(shape.size), shape.pose);
    case ShapeType::Cylinder:
      return transformed(cylinderMesh(shape.radius, shape.length, n, 1.0), shape.pose);
    case ShapeType::Mesh:
      return transformed(shape.mesh, shape.pose);
  }
  return {};
}

std::vector<Eigen::Vector3d> shapeHullPoints(const Shape& shape, int resolution)
{
  const int n = std::max(8, resolution);
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return transformed(sphereMesh(shape.radius, n, sphereHullScale(n)), shape.pose).vertices;
    case ShapeType::Cylinder:
      // The regular n-gon with vertices at r / cos(pi / n) has its edges tangent to the circle.
      return transformed(cylinderMesh(shape.radius, shape.length, n, 1.0 / std::cos(kPi / n)), shape.pose).vertices;
    case ShapeType::Box:
    case ShapeType::Mesh:
      return shapeSurface(shape, n).vertices;
  }
  return {};
}

double meshVolume(const TriangleMesh& mesh)
{
  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> edges;
  double six_v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
      ++edges[{t[k], t[(k + 1) % 3]}];
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  if (mesh.triangles.empty())
    return std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : edges)
  {
    const auto reverse = edges.find({e.first.second, e.first.first});
    if (e.second != 1 || reverse == edges.end() || reverse->second != 1)
      return std::numeric_limits<double>::quiet_NaN();
  }
  return std::abs(six_v) / 6.0;
}

double shapeVolume(const Shape& shape)
{
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return 4.0 / 3.0 * kPi * std::pow(shape.radius, 3);
    case ShapeType::Box:
      return shape.size.prod();
    case ShapeType::Cylinder:
      return kPi * shape.radius * shape.radius * shape.length;
    case ShapeType::Mesh:
      return meshVolume(shape.mesh);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double shapeDistance(const Shape& shape, const Eigen::Vector3d& point)
{
  const Vec3 q = shape.pose.inverse() * point;
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return std::max(0.0, q.norm() - shape.radius);
    case ShapeType::Box:
      return (q.cwiseAbs() - 0.5 * shape.size).cwiseMax(0.0).norm();
    case ShapeType::Cylinder:
      return std::hypot(std::max(0.0, std::hypot(q.x(), q.y()) - shape.radius),
                        std::max(0.0, std::abs(q.z()) - 0.5 * shape.length));
    case ShapeType::Mesh:
    {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& t : shape.mesh.triangles)
      {
        const Vec3 c = closestPointOnTriangle(q, shape.mesh.vertices[t[0]], shape.mesh.vertices[t[1]],
                                              shape.mesh.vertices[t[2]]);
        best = std::min(best, (c - q).norm());
      }
      return best;
    }
  }
  return 0.0;
}

Eigen::Matrix3d surfacePrincipalAxes(const TriangleMesh& surface)
{
  // Uniform distribution on a triangle (a, b, c), area A, centroid m:
  // integral of x over it = A m, of x x^T = A / 12 (a a^T + b b^T + c c^T + 9 m m^T).
  double area = 0.0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3i& t : surface.triangles)
  {
    const Vec3& a = surface.vertices[t[0]];
    const Vec3& b = surface.vertices[t[1]];
    const Vec3& c = surface.vertices[t[2]];
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 m = (a + b + c) / 3.0;
    area += A;
    first += A * m;
    second += A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + 9.0 * m * m.transpose());
  }
  if (area <= 0.0)
    return Eigen::Matrix3d::Identity();
  const Vec3 mean = first / area;
  const Eigen::Matrix3d cov = second / area - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k)
    axes.col(k) = eig.eigenvectors().col(2 - k);
  return axes;
}

// =============================================================================================
// Primitives

double primitiveVolume(const Primitive& p)
{
  return capsuleVolume(p.radius, p.is_sphere ? 0.0 : (p.b - p.a).norm());
}

double primitiveSignedDistance(const Primitive& p, const Eigen::Vector3d& point)
{
  if (p.is_sphere)
    return (point - p.a).norm() - p.radius;
  const Vec3 ab = p.b - p.a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::min(1.0, std::max(0.0, (point - p.a).dot(ab) / len2)) : 0.0;
  return (point - (p.a + s * ab)).norm() - p.radius;
}

double unionSignedDistance(const std::vector<Primitive>& primitives, const Eigen::Vector3d& point)
{
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& p : primitives)
    best = std::min(best, primitiveSignedDistance(p, point));
  return best;
}

Primitive fitCapsuleAlongAxis(const std::vector<Eigen::Vector3d>& points_in, const Eigen::Vector3d& axis,
                              bool minimise_volume)
{
  if (points_in.empty())
    throw std::invalid_argument("fitCapsuleAlongAxis: no points");
  if (!(axis.norm() > 0.0))
    throw std::invalid_argument("fitCapsuleAlongAxis: zero axis");
  const Balls balls = uniqueBalls(pointBalls(points_in));
  const Primitive p = fitAlongProjection(project(balls, axis), nullptr, minimise_volume);
  return oriented(ensureContains(p, balls));
}

Primitive fitSphere(const std::vector<Eigen::Vector3d>& points_in)
{
  if (points_in.empty())
    throw std::invalid_argument("fitSphere: no points");
  const Balls balls = uniqueBalls(pointBalls(points_in));
  return ensureContains(sphereAround(balls), balls);
}

Primitive fitCapsule(const std::vector<Eigen::Vector3d>& points, const CapsuleFitOptions& options)
{
  if (points.empty())
    throw std::invalid_argument("fitCapsule: no points");
  return capsuleAround(pointBalls(points), options);
}

Primitive fitCapsuleAroundPrimitives(const std::vector<Primitive>& primitives, const CapsuleFitOptions& options)
{
  if (primitives.empty())
    throw std::invalid_argument("fitCapsuleAroundPrimitives: no primitives");
  Balls balls;
  for (const Primitive& p : primitives)
  {
    const Balls b = primitiveBalls(p);
    balls.insert(balls.end(), b.begin(), b.end());
  }
  return capsuleAround(balls, options);
}

namespace
{
Primitive capsuleAround(const Balls& balls_in, const CapsuleFitOptions& options)
{
  const Balls balls = uniqueBalls(balls_in);
  std::vector<Vec3> candidates;
  auto add = [&](const Vec3& v) {
    if (v.norm() > 1e-12)
      candidates.push_back(v.normalized());
  };
  if (balls.size() >= 2)
  {
    const Eigen::Matrix3d axes = pointPrincipalAxes(balls);
    for (int k = 0; k < 3; ++k)
      add(axes.col(k));
  }
  for (const Vec3& h : options.axis_hints)
    add(h);
  add(Vec3::UnitX());
  add(Vec3::UnitY());
  add(Vec3::UnitZ());

  double best_v = std::numeric_limits<double>::infinity();
  Vec3 best_axis = Vec3::UnitZ();
  Primitive best;
  for (const Vec3& axis : candidates)
  {
    double v;
    const Primitive p = fitAlongProjection(project(balls, axis), &v, options.minimise_volume);
    if (v < best_v)
    {
      best_v = v;
      best_axis = axis;
      best = p;
    }
  }
  if (options.refine_axis && balls.size() >= 2)
  {
    // Pattern search over directions: tilt the axis by `step` towards 8 directions around it,
    // move where the volume drops, halve the step otherwise.
    double step = 0.2;
    for (int it = 0; it < 400 && step > options.axis_tolerance; ++it)
    {
      Vec3 e1, e2;
      orthonormalBasis(best_axis, e1, e2);
      bool improved = false;
      for (int k = 0; k < 8; ++k)
      {
        const double phi = kPi * k / 4.0;
        const Vec3 axis = (best_axis + std::tan(step) * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
        double v;
        const Primitive p = fitAlongProjection(project(balls, axis), &v, options.minimise_volume);
        if (v < best_v * (1.0 - 1e-12))
        {
          best_v = v;
          best_axis = axis;
          best = p;
          improved = true;
          break;
        }
      }
      if (!improved)
        step *= 0.5;
    }
  }
  if (options.allow_sphere)
  {
    const Primitive sphere = sphereAround(balls);
    if (primitiveVolume(sphere) <= best_v)
      best = sphere;
  }
  return oriented(ensureContains(best, balls));
}
}  // namespace

Primitive primitiveFromShape(const Shape& shape, int resolution, bool minimise_volume)
{
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return makeSphere(shape.pose.translation(), shape.radius);
    case ShapeType::Cylinder:
    {
      // The capsule on the cylinder's axis between its end-face centres, with its radius: the
      // thinnest capsule that contains it (the rims are at distance r from the axis).
      const Vec3 half = shape.pose.linear() * Vec3(0, 0, 0.5 * shape.length);
      return oriented(makeCapsule(shape.pose.translation() - half, shape.pose.translation() + half, shape.radius));
    }
    case ShapeType::Box:
    {
      int longest = 0;
      shape.size.maxCoeff(&longest);
      return fitCapsuleAlongAxis(shapeHullPoints(shape, resolution), shape.pose.linear().col(longest), minimise_volume);
    }
    case ShapeType::Mesh:
    {
      const TriangleMesh surface = shapeSurface(shape, resolution);
      return fitPoints(surface.vertices, surface, {}, true, minimise_volume);
    }
  }
  throw std::invalid_argument("primitiveFromShape: unknown shape type");
}

std::vector<std::vector<Eigen::Vector3d>> slabPoints(const TriangleMesh& surface, const Eigen::Vector3d& axis_in,
                                                     const std::vector<double>& cuts)
{
  const Vec3 axis = axis_in.normalized();
  const int slabs = static_cast<int>(cuts.size()) - 1;
  std::vector<Points> out(std::max(0, slabs));
  if (slabs <= 0)
    return out;
  std::vector<double> t(surface.vertices.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = surface.vertices[i].dot(axis);
  // Clips a convex polygon to {x: sign * (axis . x - level) <= 0} (Sutherland-Hodgman, one plane).
  auto clip = [&](const Points& poly, double level, double sign) {
    Points result;
    for (std::size_t i = 0; i < poly.size(); ++i)
    {
      const Vec3& p = poly[i];
      const Vec3& q = poly[(i + 1) % poly.size()];
      const double dp = sign * (p.dot(axis) - level), dq = sign * (q.dot(axis) - level);
      if (dp <= 0.0)
        result.push_back(p);
      if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0))
      {
        Vec3 x = p + (dp / (dp - dq)) * (q - p);
        // Put the intersection exactly on the plane so both neighbouring slabs get it.
        x += (level - x.dot(axis)) * axis;
        result.push_back(x);
      }
    }
    return result;
  };
  for (const Eigen::Vector3i& tri : surface.triangles)
  {
    const double lo = std::min({t[tri[0]], t[tri[1]], t[tri[2]]});
    const double hi = std::max({t[tri[0]], t[tri[1]], t[tri[2]]});
    const Points poly = {surface.vertices[tri[0]], surface.vertices[tri[1]], surface.vertices[tri[2]]};
    for (int s = 0; s < slabs; ++s)
    {
      // The outer slabs extend to infinity so that nothing is lost to rounding at the ends.
      const double a = s == 0 ? -std::numeric_limits<double>::infinity() : cuts[s];
      const double b = s == slabs - 1 ? std::numeric_limits<double>::infinity() : cuts[s + 1];
      if (hi < a || lo > b)
        continue;
      Points piece = poly;
      if (std::isfinite(a) && lo < a)
        piece = clip(piece, a, -1.0);
      if (!piece.empty() && std::isfinite(b) && hi > b)
        piece = clip(piece, b, 1.0);
      out[s].insert(out[s].end(), piece.begin(), piece.end());
    }
  }
  return out;
}

std::vector<Primitive> fitSplit(const TriangleMesh& surface, const Eigen::Vector3d& axis_in, int pieces,
                                std::vector<std::vector<Eigen::Vector3d>>* piece_points, bool minimise_volume)
{
  if (surface.vertices.empty())
    throw std::invalid_argument("fitSplit: empty surface");
  const Vec3 axis = axis_in.normalized();
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const Vec3& v : surface.vertices)
  {
    t_min = std::min(t_min, v.dot(axis));
    t_max = std::max(t_max, v.dot(axis));
  }
  pieces = std::max(1, pieces);
  std::vector<double> cuts(pieces + 1);
  for (int i = 0; i <= pieces; ++i)
    cuts[i] = t_min + (t_max - t_min) * i / pieces;

  // Fit of one slab: without the axis refinement while the cuts move (speed), with it at the end.
  auto fitSlab = [&](const Points& pts, bool refine) -> Primitive {
    if (pts.empty())
      return Primitive{};
    return fitPoints(pts, TriangleMesh{}, {axis}, refine, minimise_volume);
  };
  auto slabVolume = [&](const Points& pts) { return pts.empty() ? 0.0 : primitiveVolume(fitSlab(pts, false)); };

  std::vector<Points> slabs = slabPoints(surface, axis, cuts);
  std::vector<double> volumes(pieces);
  for (int s = 0; s < pieces; ++s)
    volumes[s] = slabVolume(slabs[s]);
  // Coordinate descent on the interior cuts: each cut moves by +-step if that lowers the volume
  // of its two slabs; the step halves when no cut moves.
  double step = 0.25 * (t_max - t_min) / pieces;
  for (int round = 0; round < 12 && pieces > 1 && step > 1e-4 * (t_max - t_min); ++round)
  {
    bool moved = false;
    for (int c = 1; c < pieces; ++c)
    {
      for (double dir : {1.0, -1.0})
      {
        const double candidate = cuts[c] + dir * step;
        if (candidate <= cuts[c - 1] + 1e-9 || candidate >= cuts[c + 1] - 1e-9)
          continue;
        // Slabs c-1 and c between the neighbouring cuts (the outer ones stay unbounded).
        std::vector<double> probe = cuts;
        probe[c] = candidate;
        const std::vector<Points> two = slabPoints(surface, axis, probe);
        const double v = slabVolume(two[c - 1]) + slabVolume(two[c]);
        if (v < volumes[c - 1] + volumes[c] - 1e-15)
        {
          cuts[c] = candidate;
          slabs[c - 1] = two[c - 1];
          slabs[c] = two[c];
          volumes[c - 1] = slabVolume(slabs[c - 1]);
          volumes[c] = slabVolume(slabs[c]);
          moved = true;
          break;
        }
      }
    }
    if (!moved)
      step *= 0.5;
  }
  std::vector<Primitive> out;
  std::vector<Points> kept;
  for (int s = 0; s < pieces; ++s)
  {
    if (slabs[s].empty())
      continue;
    out.push_back(fitSlab(slabs[s], true));
    kept.push_back(slabs[s]);
  }
  if (piece_points)
    *piece_points = kept;
  return out;
}

// =============================================================================================
// Fit of one link

FitMetrics evaluateFit(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes,
                       const LinkFitOptions& options)
{
  FitMetrics m;
  std::mt19937 rng(options.seed);
  // Exact where a formula exists (one primitive; one shape), Monte Carlo over the bounding box
  // of the primitives (which contains the geometry) for unions, on the same samples for both.
  const bool primitives_exact = primitives.size() == 1;
  const bool geometry_exact = shapes.size() == 1;
  if (primitives_exact)
    m.primitive_volume = primitiveVolume(primitives[0]);
  if (geometry_exact)
    m.geometry_volume = shapeVolume(shapes[0]);
  if (!primitives_exact || !geometry_exact)
  {
    m.volume_estimated = true;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Primitive& p : primitives)
    {
      lo = lo.cwiseMin(p.a.cwiseMin(p.b) - Vec3::Constant(p.radius));
      hi = hi.cwiseMax(p.a.cwiseMax(p.b) + Vec3::Constant(p.radius));
    }
    bool geometry_known = true;
    for (const Shape& s : shapes)
      if (!std::isfinite(shapeVolume(s)))
        geometry_known = false;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int in_primitives = 0, in_geometry = 0;
    for (int k = 0; k < options.volume_samples; ++k)
    {
      const Vec3 x = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      if (!primitives_exact && unionSignedDistance(primitives, x) <= 0.0)
        ++in_primitives;
      if (!geometry_exact && geometry_known &&
          std::any_of(shapes.begin(), shapes.end(), [&](const Shape& s) { return insideShape(s, x); }))
        ++in_geometry;
    }
    const double box = (hi - lo).prod() / std::max(1, options.volume_samples);
    if (!primitives_exact)
      m.primitive_volume = in_primitives * box;
    if (!geometry_exact)
      m.geometry_volume = geometry_known ? in_geometry * box : std::numeric_limits<double>::quiet_NaN();
  }
  // Protrusion: points on the surface of the union (on one primitive, not inside another).
  for (std::size_t i = 0; i < primitives.size(); ++i)
  {
    for (const Vec3& x : samplePrimitiveSurface(primitives[i], options.surface_samples))
    {
      bool covered = false;
      for (std::size_t j = 0; j < primitives.size() && !covered; ++j)
        covered = j != i && primitiveSignedDistance(primitives[j], x) < -1e-9;
      if (covered)
        continue;
      double d = std::numeric_limits<double>::infinity();
      for (const Shape& s : shapes)
        d = std::min(d, shapeDistance(s, x));
      m.max_protrusion = std::max(m.max_protrusion, d);
    }
  }
  // Containment: points of the geometry's surface (every vertex and random points).
  for (const Shape& s : shapes)
    for (const Vec3& x : sampleSurface(shapeSurface(s, options.resolution), options.surface_samples, rng))
      m.containment_error = std::max(m.containment_error, unionSignedDistance(primitives, x));
  return m;
}

LinkFit fitLink(const std::vector<Shape>& shapes, const LinkFitOptions& options)
{
  if (shapes.empty())
    throw std::invalid_argument("fitLink: no geometry");
  const int max_fine = std::max(1, std::min(options.max_fine, kMaxFinePrimitives));
  const bool mv = options.minimise_volume;
  LinkFit fit;

  // Fine: the exact primitives of cylinders and spheres; a mesh or box split along its own axis
  // into the fewest slabs whose total volume is within fine_tolerance of the best up to max_fine.
  std::vector<Vec3> hints;  // the shapes' axes, candidates for the coarse axis
  for (const Shape& s : shapes)
  {
    const Primitive whole = primitiveFromShape(s, options.resolution, mv);
    if (!whole.is_sphere)
      hints.push_back(primitiveAxis(whole));
    if (s.type == ShapeType::Sphere || s.type == ShapeType::Cylinder)
    {
      fit.fine.push_back(whole);
      continue;
    }
    const TriangleMesh surface = shapeSurface(s, options.resolution);
    const Eigen::Matrix3d principal = surfacePrincipalAxes(surface);
    for (int k = 0; k < 3; ++k)
      hints.push_back(principal.col(k));
    // Split across the shape's capsule axis (its main principal axis if that is a sphere).
    const Vec3 axis = whole.is_sphere ? Vec3(principal.col(0)) : Vec3(primitiveAxis(whole).normalized());
    std::vector<std::vector<Primitive>> by_count = {{whole}};
    for (int k = 2; k <= max_fine; ++k)
      by_count.push_back(fitSplit(surface, axis, k, nullptr, mv));
    // The volume of the UNION of the pieces decides (their sum would count the overlaps at the
    // cuts twice and favour one piece): estimated on one common set of random points, so the
    // counts compare without sampling noise between them.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& set : by_count)
      for (const Primitive& p : set)
      {
        lo = lo.cwiseMin(p.a.cwiseMin(p.b) - Vec3::Constant(p.radius));
        hi = hi.cwiseMax(p.a.cwiseMax(p.b) + Vec3::Constant(p.radius));
      }
    std::mt19937 rng(options.seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<int> inside(by_count.size(), 0);
    for (int n = 0; n < options.volume_samples; ++n)
    {
      const Vec3 x = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      for (std::size_t k = 0; k < by_count.size(); ++k)
        if (unionSignedDistance(by_count[k], x) <= 0.0)
          ++inside[k];
    }
    // The coarse primitive has to contain the pieces: a split whose pieces stand out sideways
    // (e.g. a flat end fitted across the axis) would inflate it. Such splits are not candidates.
    std::vector<bool> admissible(by_count.size(), true);
    for (std::size_t k = 1; k < by_count.size(); ++k)
    {
      CapsuleFitOptions around;
      around.refine_axis = false;
      around.minimise_volume = mv;
      around.axis_hints = {axis};
      admissible[k] = primitiveVolume(fitCapsuleAroundPrimitives(by_count[k], around)) <=
                      primitiveVolume(whole) * (1.0 + options.coarse_tolerance);
    }
    int best = inside[0];
    for (std::size_t k = 1; k < by_count.size(); ++k)
      if (admissible[k])
        best = std::min(best, inside[k]);
    std::size_t chosen = 0;
    while (!admissible[chosen] || inside[chosen] > best * (1.0 + options.fine_tolerance))
      ++chosen;
    fit.fine.insert(fit.fine.end(), by_count[chosen].begin(), by_count[chosen].end());
  }
  // Too many: merge the two whose common capsule adds the least volume (it contains both).
  while (static_cast<int>(fit.fine.size()) > max_fine)
  {
    double best_gain = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 1;
    Primitive best_merged;
    for (std::size_t i = 0; i < fit.fine.size(); ++i)
    {
      for (std::size_t j = i + 1; j < fit.fine.size(); ++j)
      {
        CapsuleFitOptions merge;
        merge.refine_axis = false;
        merge.minimise_volume = mv;
        merge.axis_hints = {primitiveAxis(fit.fine[i]), primitiveAxis(fit.fine[j])};
        const Primitive merged = fitCapsuleAroundPrimitives({fit.fine[i], fit.fine[j]}, merge);
        const double gain = primitiveVolume(merged) - primitiveVolume(fit.fine[i]) - primitiveVolume(fit.fine[j]);
        if (gain < best_gain)
        {
          best_gain = gain;
          bi = i;
          bj = j;
          best_merged = merged;
        }
      }
    }
    fit.fine.erase(fit.fine.begin() + bj);
    fit.fine[bi] = best_merged;
  }

  // Coarse: one primitive around the fine ones, so that coarse contains fine contains geometry
  // and the coarse distance is a lower bound of the fine distance (the warning-zone test of
  // Section II then never misses a pair whose fine model is closer).
  if (fit.fine.size() == 1)
  {
    fit.coarse = fit.fine[0];
  }
  else
  {
    CapsuleFitOptions coarse;
    coarse.minimise_volume = mv;
    coarse.axis_hints = hints;
    fit.coarse = fitCapsuleAroundPrimitives(fit.fine, coarse);
  }

  fit.coarse_metrics = evaluateFit({fit.coarse}, shapes, options);
  fit.fine_metrics = evaluateFit(fit.fine, shapes, options);
  return fit;
}

// =============================================================================================
// Geometry of a URDF

TriangleMesh weldVertices(const TriangleMesh& mesh)
{
  // STL stores every triangle with its own three vertices (and importers keep vertices apart
  // whose normals differ): without welding, no edge is shared and the mesh is not closed.
  std::map<std::array<long long, 3>, int> index;
  TriangleMesh out;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
  {
    const Vec3& v = mesh.vertices[i];
    const std::array<long long, 3> key = {std::llround(v.x() / kDuplicate), std::llround(v.y() / kDuplicate),
                                          std::llround(v.z() / kDuplicate)};
    const auto it = index.find(key);
    if (it != index.end())
      remap[i] = it->second;
    else
    {
      remap[i] = static_cast<int>(out.vertices.size());
      index.emplace(key, remap[i]);
      out.vertices.push_back(v);
    }
  }
  for (const Eigen::Vector3i& t : mesh.triangles)
  {
    const Eigen::Vector3i r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2])  // drop triangles that collapsed
      out.triangles.push_back(r);
  }
  return out;
}

std::vector<LinkGeometry> collectGeometry(const urdf::ModelInterface& urdf, const std::vector<std::string>& link_names,
                                          const MeshLoader& loader, bool per_link_visual_fallback)
{
  bool any_collision = false;
  for (const std::string& name : link_names)
  {
    const urdf::LinkConstSharedPtr link = urdf.getLink(name);
    if (link && (link->collision || !link->collision_array.empty()))
      any_collision = true;
  }
  const bool use_visual = per_link_visual_fallback || !any_collision;
  std::vector<LinkGeometry> out;
  for (const std::string& name : link_names)
  {
    const urdf::LinkConstSharedPtr link = urdf.getLink(name);
    if (!link)
      continue;
    LinkGeometry geometry;
    geometry.link = name;
    struct Element
    {
      std::string kind;
      urdf::Pose origin;
      urdf::GeometrySharedPtr geometry;
    };
    std::vector<Element> elements;
    for (const urdf::CollisionSharedPtr& c : link->collision_array)
      if (c)
        elements.push_back({"collision", c->origin, c->geometry});
    if (elements.empty() && link->collision)
      elements.push_back({"collision", link->collision->origin, link->collision->geometry});
    if (elements.empty())
    {
      std::vector<Element> visual;
      for (const urdf::VisualSharedPtr& v : link->visual_array)
        if (v)
          visual.push_back({"visual", v->origin, v->geometry});
      if (visual.empty() && link->visual)
        visual.push_back({"visual", link->visual->origin, link->visual->geometry});
      if (use_visual)
      {
        elements = visual;
        geometry.from_visual = !elements.empty();
      }
      else
      {
        geometry.ignored_visual = !visual.empty();
      }
    }
    for (std::size_t i = 0; i < elements.size(); ++i)
    {
      const Element& e = elements[i];
      const std::string where = e.kind + "[" + std::to_string(i) + "]";
      if (!e.geometry)
      {
        geometry.errors.push_back(where + ": no geometry");
        continue;
      }
      Shape shape;
      const urdf::Pose& o = e.origin;
      shape.pose = Eigen::Isometry3d::Identity();
      shape.pose.translation() = Vec3(o.position.x, o.position.y, o.position.z);
      shape.pose.linear() = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z)
                                .normalized()
                                .toRotationMatrix();
      bool ok = true;
      switch (e.geometry->type)
      {
        case urdf::Geometry::SPHERE:
        {
          shape.type = ShapeType::Sphere;
          shape.radius = std::static_pointer_cast<urdf::Sphere>(e.geometry)->radius;
          shape.source = where + " sphere";
          ok = shape.radius > 0.0;
          break;
        }
        case urdf::Geometry::BOX:
        {
          const auto box = std::static_pointer_cast<urdf::Box>(e.geometry);
          shape.type = ShapeType::Box;
          shape.size = Vec3(box->dim.x, box->dim.y, box->dim.z);
          shape.source = where + " box";
          ok = shape.size.minCoeff() > 0.0;
          break;
        }
        case urdf::Geometry::CYLINDER:
        {
          const auto cyl = std::static_pointer_cast<urdf::Cylinder>(e.geometry);
          shape.type = ShapeType::Cylinder;
          shape.radius = cyl->radius;
          shape.length = cyl->length;
          shape.source = where + " cylinder";
          ok = shape.radius > 0.0 && shape.length >= 0.0;
          break;
        }
        case urdf::Geometry::MESH:
        {
          const auto mesh = std::static_pointer_cast<urdf::Mesh>(e.geometry);
          shape.type = ShapeType::Mesh;
          shape.source = where + " mesh " + mesh->filename;
          try
          {
            shape.mesh = loader(mesh->filename);
          }
          catch (const std::exception& ex)
          {
            geometry.errors.push_back(where + ": mesh '" + mesh->filename + "': " + ex.what());
            continue;
          }
          shape.mesh = weldVertices(shape.mesh);
          if (shape.mesh.triangles.empty())
          {
            geometry.errors.push_back(where + ": mesh '" + mesh->filename + "': no triangles");
            continue;
          }
          const Vec3 scale(mesh->scale.x, mesh->scale.y, mesh->scale.z);
          for (Vec3& v : shape.mesh.vertices)
            v = v.cwiseProduct(scale);
          break;
        }
        default:
          geometry.errors.push_back(where + ": unknown geometry type");
          continue;
      }
      if (!ok)
      {
        geometry.errors.push_back(where + ": " + shape.source + " with a zero or negative size");
        continue;
      }
      geometry.shapes.push_back(shape);
    }
    out.push_back(geometry);
  }
  return out;
}

// =============================================================================================
// Robot level

CapsuleModel makeCapsuleModel(const KinematicModel& model, const std::vector<Segment>& segments)
{
  CapsuleModel capsules;
  capsules.segments = segments;
  for (Segment& s : capsules.segments)
  {
    s.link_index = model.linkIndex(s.link);
    if (s.link_index < 0)
      throw std::invalid_argument("makeCapsuleModel: unknown link '" + s.link + "'");
    if (s.fine.empty())
      s.fine.push_back(s.coarse);
  }
  const int n = static_cast<int>(capsules.segments.size());
  for (int a = 0; a < n; ++a)
  {
    for (int b = a + 1; b < n; ++b)
    {
      bool adjacent = true;
      for (int link : model.linksBetween(capsules.segments[a].link_index, capsules.segments[b].link_index))
        if (capsules.segmentIndex(model.linkName(link)) >= 0)
          adjacent = false;
      (adjacent ? capsules.excluded : capsules.pairs).push_back(SegmentPair{a, b});
    }
  }
  return capsules;
}

std::vector<SegmentPair> rigidPairs(const KinematicModel& model, const CapsuleModel& capsules)
{
  std::vector<SegmentPair> out;
  for (const SegmentPair& pair : capsules.pairs)
  {
    const int la = capsules.segments[pair.a].link_index, lb = capsules.segments[pair.b].link_index;
    bool rigid = true;
    // A DOF moves one link relative to the other exactly when it moves one and not the other
    // (a joint on the tree path between them).
    for (int d = 0; d < model.dofCount() && rigid; ++d)
      rigid = model.dofMovesLink(d, la) == model.dofMovesLink(d, lb);
    if (rigid)
      out.push_back(pair);
  }
  return out;
}

namespace
{
void sampleRange(const Dof& dof, double& lo, double& hi)
{
  lo = std::isfinite(dof.lower) ? dof.lower : -kPi;
  hi = std::isfinite(dof.upper) ? dof.upper : kPi;
}

Eigen::VectorXd middlePosture(const KinematicModel& model, double max_mid_range)
{
  Eigen::VectorXd q(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const Dof& d = model.dofs()[i];
    if (std::isfinite(d.lower) && std::isfinite(d.upper) && d.upper - d.lower <= max_mid_range)
      q[i] = 0.5 * (d.lower + d.upper);
    else
      q[i] = std::min(std::max(0.0, d.lower), d.upper);
  }
  return q;
}

Eigen::VectorXd clampToLimits(const KinematicModel& model, Eigen::VectorXd q)
{
  for (int i = 0; i < model.dofCount(); ++i)
    q[i] = std::min(std::max(q[i], model.dofs()[i].lower), model.dofs()[i].upper);
  return q;
}
}  // namespace

ContactSampling sampleContacts(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                               int samples, std::uint32_t seed)
{
  ContactSampling out;
  out.seed = seed;
  out.samples = samples;
  out.contact_count.assign(capsules.pairs.size(), 0);
  out.yellow_count.assign(capsules.pairs.size(), 0);
  out.min_distance.assign(capsules.pairs.size(), std::numeric_limits<double>::infinity());
  if (capsules.pairs.empty())
    return out;
  const SelfDistanceCalculator distance(model, capsules, zones);
  SelfDistanceResult result = distance.makeResult();
  KinematicState state = model.makeState();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(model.dofCount());
  for (int k = 0; k < samples; ++k)
  {
    for (int i = 0; i < model.dofCount(); ++i)
    {
      double lo, hi;
      sampleRange(model.dofs()[i], lo, hi);
      q[i] = lo + (hi - lo) * unit(rng);
    }
    model.forwardKinematics(q, state);
    distance.compute(state, result);
    // Every pair in contact is inside the warning zone, so it is in result.pairs.
    for (const PairDistance& p : result.pairs)
    {
      out.min_distance[p.pair] = std::min(out.min_distance[p.pair], p.distance);
      if (p.distance <= 0.0)
        ++out.contact_count[p.pair];
      if (p.distance < zones.yellow_zone)
        ++out.yellow_count[p.pair];
    }
  }
  return out;
}

RestPostureResult findRestPosture(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                                  const RestPostureOptions& options)
{
  RestPostureResult out;
  const Eigen::VectorXd middle = middlePosture(model, options.max_mid_range);
  out.q = middle;
  out.method = "mid-range";
  if (capsules.pairs.empty())
  {
    out.min_distance = std::numeric_limits<double>::infinity();
    out.clear = true;
    return out;
  }
  const double target = zones.yellow_zone + options.margin;
  const SelfDistanceCalculator distance(model, capsules, zones);
  SelfDistanceResult result = distance.makeResult();
  KinematicState state = model.makeState();
  Eigen::MatrixXd ja(3, model.dofCount()), jb(3, model.dofCount());
  auto evaluate = [&](const Eigen::VectorXd& q) {
    model.forwardKinematics(q, state);
    distance.compute(state, result);
    return result.minimum.distance;
  };
  // The virtual-force push of eq. 9 with C = I: dq = J_p^T n s, J_p = J_b - J_a, s chosen so the
  // first-order gap change n^T J_p dq equals the missing distance (plus a little, so it ends
  // beyond the target rather than on it).
  auto push = [&](Eigen::VectorXd q, int& iterations) {
    for (iterations = 0; iterations < options.max_iterations; ++iterations)
    {
      const double d = evaluate(q);
      if (d >= target)
        break;
      const PairDistance& p = result.minimum;
      model.pointJacobian(state, p.link_a, p.point_a, ja);
      model.pointJacobian(state, p.link_b, p.point_b, jb);
      const Eigen::VectorXd g = (jb - ja).transpose() * p.normal;
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-12))
        break;  // no DOF moves this pair apart
      Eigen::VectorXd dq = g * ((target - d) * 1.2 + 1e-4) / g2;
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options.max_step)
        dq *= options.max_step / largest;
      const Eigen::VectorXd next = clampToLimits(model, q + dq);
      if ((next - q).norm() < 1e-12)
        break;  // pinned at the limits
      q = next;
    }
    return q;
  };
  auto finish = [&](const Eigen::VectorXd& q) {
    out.q = q;
    out.min_distance = evaluate(q);
    out.clear = out.min_distance >= target;
    if (result.minimum.link_a >= 0)
      out.closest_pair = model.linkName(result.minimum.link_a) + " - " + model.linkName(result.minimum.link_b);
  };

  if (evaluate(middle) >= target)
  {
    finish(middle);
    return out;
  }
  int iterations = 0;
  Eigen::VectorXd q = push(middle, iterations);
  out.iterations = iterations;
  if (evaluate(q) >= target)
  {
    out.method = "mid-range, pushed apart by the virtual-force map of eq. 9 (" + std::to_string(iterations) + " steps)";
    finish(q);
    return out;
  }
  // Random postures around the middle, growing spread; the clear one nearest to the middle (in
  // range-normalised units) wins.
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd half_range(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    double lo, hi;
    sampleRange(model.dofs()[i], lo, hi);
    half_range[i] = std::min(0.5 * (hi - lo), 0.5 * options.max_mid_range);
  }
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best;
  for (int k = 0; k < options.random_trials; ++k)
  {
    const double spread = std::min(1.0, 0.05 + k * 1.0 / options.random_trials);
    Eigen::VectorXd candidate(model.dofCount());
    for (int i = 0; i < model.dofCount(); ++i)
      candidate[i] = middle[i] + spread * half_range[i] * unit(rng);
    candidate = clampToLimits(model, candidate);
    const double cost = (candidate - middle).cwiseQuotient(half_range.cwiseMax(1e-9)).norm();
    if (cost >= best_cost)
      continue;
    if (evaluate(candidate) >= target)
    {
      best_cost = cost;
      best = candidate;
    }
  }
  if (best.size() == 0)
  {
    out.method = "mid-range, pushed apart by eq. 9 and " + std::to_string(options.random_trials) +
                 " random postures: none clear of the yellow zone";
    finish(q);
    return out;
  }
  out.method = "random posture nearest to mid-range that is clear (" + std::to_string(options.random_trials) +
               " tried, seed " + std::to_string(options.seed) + ")";
  finish(best);
  return out;
}

int findTrunkLink(const KinematicModel& model)
{
  const int n = model.linkCount();
  std::vector<std::vector<int>> children(n);
  for (int l = 0; l < n; ++l)
    if (model.parentLink(l) >= 0)
      children[model.parentLink(l)].push_back(l);
  // Does the subtree hanging from `l` (the joint to its parent included) hold a movable joint?
  std::function<bool(int)> hasMovable = [&](int l) {
    const int j = model.parentJoint(l);
    if (j >= 0 && model.joints()[j].dof >= 0)
      return true;
    for (int c : children[l])
      if (hasMovable(c))
        return true;
    return false;
  };
  std::function<int(int)> depth = [&](int l) { return model.parentLink(l) < 0 ? 0 : 1 + depth(model.parentLink(l)); };
  int best = -1, best_depth = -1;
  for (int l = 0; l < n; ++l)
  {
    int branches = 0;
    for (int c : children[l])
      if (hasMovable(c))
        ++branches;
    if (branches >= 3 && depth(l) > best_depth)
    {
      best = l;
      best_depth = depth(l);
    }
  }
  return best;
}

std::vector<int> trunkChain(const KinematicModel& model)
{
  std::vector<int> out;
  for (int l = findTrunkLink(model); l >= 0; l = model.parentLink(l))
    out.push_back(l);
  return out;
}

namespace
{
std::string sideName(const KinematicModel& model, int trunk, int frame, const Eigen::VectorXd& posture)
{
  KinematicState state = model.makeState();
  model.forwardKinematics(posture, state);
  const Eigen::Isometry3d& trunk_pose = state.link_poses[trunk >= 0 ? trunk : model.rootLink()];
  const double y = (trunk_pose.inverse() * state.link_poses[frame].translation()).y();
  if (y > 1e-6)
    return "left_arm";
  if (y < -1e-6)
    return "right_arm";
  return "";
}

std::string topicSafe(const std::string& link)
{
  std::string name;
  for (char c : link)
    name += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])))
    name = "effector_" + name;
  return name;
}

std::vector<Effector> nameEffectors(const KinematicModel& model, const std::vector<int>& frames,
                                    const Eigen::VectorXd& posture)
{
  const int trunk = findTrunkLink(model);
  std::vector<Effector> out;
  std::set<std::string> used;
  for (int f : frames)
  {
    Effector e;
    e.frame = model.linkName(f);
    e.link_index = f;
    e.name = sideName(model, trunk, f, posture);
    if (e.name.empty() || used.count(e.name))
      e.name = topicSafe(e.frame);
    used.insert(e.name);
    out.push_back(e);
  }
  // Left first, as the hand-written configs list them.
  std::stable_sort(out.begin(), out.end(), [](const Effector& a, const Effector& b) {
    return a.name == "left_arm" && b.name != "left_arm";
  });
  return out;
}
}  // namespace

std::vector<Effector> findArmEffectors(const KinematicModel& model, const Eigen::VectorXd& posture)
{
  const int trunk = findTrunkLink(model);
  if (trunk < 0)
    return {};
  const int n = model.linkCount();
  std::vector<std::vector<int>> children(n);
  for (int l = 0; l < n; ++l)
    if (model.parentLink(l) >= 0)
      children[model.parentLink(l)].push_back(l);
  // The deepest chain below a link: (DOFs, links) and its leaf; DOFs count first.
  struct Chain
  {
    int dofs = 0;
    int links = 0;
    int leaf = -1;
  };
  std::function<Chain(int)> chain = [&](int l) {
    Chain best{0, 0, l};
    for (int c : children[l])
    {
      Chain sub = chain(c);
      const int j = model.parentJoint(c);
      sub.dofs += (j >= 0 && model.joints()[j].dof >= 0) ? 1 : 0;
      sub.links += 1;
      if (sub.dofs > best.dofs || (sub.dofs == best.dofs && sub.links > best.links))
        best = sub;
    }
    return best;
  };
  std::vector<Chain> branches;
  for (int c : children[trunk])
  {
    Chain sub = chain(c);
    const int j = model.parentJoint(c);
    sub.dofs += (j >= 0 && model.joints()[j].dof >= 0) ? 1 : 0;
    sub.links += 1;
    if (sub.dofs > 0)
      branches.push_back(sub);
  }
  std::stable_sort(branches.begin(), branches.end(), [](const Chain& a, const Chain& b) {
    return a.dofs != b.dofs ? a.dofs > b.dofs : a.links > b.links;
  });
  std::vector<int> frames;
  for (std::size_t i = 0; i < branches.size() && i < 2; ++i)
    frames.push_back(branches[i].leaf);
  return nameEffectors(model, frames, posture);
}

std::vector<Effector> namedEffectors(const KinematicModel& model, const std::vector<std::string>& frames,
                                     const Eigen::VectorXd& posture)
{
  std::vector<int> links;
  for (const std::string& f : frames)
  {
    const int l = model.linkIndex(f);
    if (l < 0)
      throw std::invalid_argument("--effector " + f + ": no such link in the URDF");
    links.push_back(l);
  }
  return nameEffectors(model, links, posture);
}

}  // namespace self_collision_avoidance
