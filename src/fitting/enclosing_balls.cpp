// Smallest enclosing balls of points and of balls (see capsule_fit.h, fitSphere).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace fitting_detail
{
namespace
{
// Smallest enclosing ball in D dimensions: Welzl's algorithm in the move-to-front form of
// Gaertner ("Fast and robust smallest enclosing balls", ESA 1999). The recursion is at most
// D + 1 deep, the work expected linear in the number of points.
template <int D>
class MinBall
{
public:
  using Vec = Eigen::Matrix<double, D, 1>;

  explicit MinBall(const std::vector<Vec>& points)
    : points_(points), next_(points.size() + 1), prev_(points.size() + 1), end_(static_cast<int>(points.size()))
  {
    // The order is a doubly linked list over indices, node end_ its sentinel: move-to-front
    // without a heap allocation per point.
    const int n = end_;
    for (int i = 0; i <= n; ++i)
    {
      next_[i] = i == n ? 0 : i + 1;
      prev_[i] = i == 0 ? n : i - 1;
    }
    support_count_ = 0;
    moveToFront(end_);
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
    // At most D columns: fixed maximum sizes keep the small systems off the heap.
    using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, D, D>;
    using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, D, 1>;
    Eigen::Matrix<double, D, Eigen::Dynamic, 0, D, D> A(D, k);
    Vector b(k);
    for (int j = 0; j < k; ++j)
    {
      A.col(j) = support_[j + 1] - p0;
      b[j] = 0.5 * A.col(j).squaredNorm();
    }
    const Matrix M = A.transpose() * A;
    const Eigen::FullPivLU<Matrix> lu(M);
    // An affinely dependent support (rounding) has no circumsphere; the pseudo-solution of the
    // rank-deficient system is still a ball through the independent points, and the final radius
    // is recomputed from the data anyway.
    const Vector l = lu.rank() == k ? Vector(lu.solve(b)) : Vector(M.completeOrthogonalDecomposition().solve(b));
    center_ = p0 + A * l;
    squared_radius_ = (center_ - p0).squaredNorm();
  }

  // Welzl's recursion over the points before `end` in the current order.
  void moveToFront(int end)
  {
    ballOfSupport();
    if (support_count_ == D + 1)
      return;
    for (int it = next_[end_]; it != end;)
    {
      const int next = next_[it];
      if (!contains(points_[it]))
      {
        support_[support_count_++] = points_[it];
        moveToFront(it);
        --support_count_;
        toFront(it);
      }
      it = next;
    }
  }

  void toFront(int i)
  {
    if (next_[end_] == i)
      return;
    next_[prev_[i]] = next_[i];
    prev_[next_[i]] = prev_[i];
    next_[i] = next_[end_];
    prev_[i] = end_;
    prev_[next_[end_]] = i;
    next_[end_] = i;
  }

  const std::vector<Vec>& points_;
  std::vector<int> next_, prev_;
  int end_;
  Vec support_[D + 1];
  int support_count_ = 0;
  Vec center_ = Vec::Zero();
  double squared_radius_ = -1.0;
  double radius_ = 0.0;
};

// The coordinate axes and the diagonals of the unit cube, both signs: the directions of the
// pattern search of enclosingBall.
template <int D>
std::vector<Eigen::Matrix<double, D, 1>> searchDirections()
{
  using Vec = Eigen::Matrix<double, D, 1>;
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
  return directions;
}
}  // namespace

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
    const std::vector<Vec> directions = searchDirections<D>();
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

template std::pair<Eigen::Vector2d, double> enclosingBall<2>(const std::vector<Eigen::Vector2d>&,
                                                             const std::vector<double>&);
template std::pair<Eigen::Vector3d, double> enclosingBall<3>(const std::vector<Eigen::Vector3d>&,
                                                             const std::vector<double>&);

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

Primitive ensureContains(Primitive p, const Balls& balls)
{
  double worst = 0.0;
  for (const Ball& b : balls)
    worst = std::max(worst, primitiveSignedDistance(p, b.c) + b.w);
  if (worst > 0.0)
    p.radius += worst + 1e-12;
  return p;
}
}  // namespace fitting_detail

using namespace fitting_detail;

Primitive fitSphere(const std::vector<Eigen::Vector3d>& points_in)
{
  if (points_in.empty())
    throw std::invalid_argument("fitSphere: no points");
  const Balls balls = uniqueBalls(pointBalls(points_in));
  return ensureContains(sphereAround(balls), balls);
}

}  // namespace self_collision_avoidance
