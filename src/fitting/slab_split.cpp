// A surface cut by planes across an axis into slabs, or across two axes into the cells of a grid,
// one capsule per piece (see capsule_fit.h, slabPoints, fitSplit, gridPoints and fitGrid).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace self_collision_avoidance
{
using namespace fitting_detail;

namespace
{
// Clips a convex polygon to {x: sign * (axis . x - level) <= 0} (Sutherland-Hodgman, one plane).
Points clipToHalfSpace(const Points& poly, const Vec3& axis, double level, double sign)
{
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
}

// The part of a convex polygon whose coordinate t = axis . x is in [a, b] (an infinite bound
// does not clip): nothing is lost to rounding at the outer ends.
Points clipToRange(Points poly, const Vec3& axis, double a, double b)
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : poly)
  {
    lo = std::min(lo, p.dot(axis));
    hi = std::max(hi, p.dot(axis));
  }
  if (poly.empty() || hi < a || lo > b)
    return {};
  if (std::isfinite(a) && lo < a)
    poly = clipToHalfSpace(poly, axis, a, -1.0);
  if (!poly.empty() && std::isfinite(b) && hi > b)
    poly = clipToHalfSpace(poly, axis, b, 1.0);
  return poly;
}

// Bounds of piece s of `cuts`: the outer pieces extend to infinity.
void pieceBounds(const std::vector<double>& cuts, int s, double& a, double& b)
{
  const int pieces = static_cast<int>(cuts.size()) - 1;
  a = s == 0 ? -std::numeric_limits<double>::infinity() : cuts[s];
  b = s == pieces - 1 ? std::numeric_limits<double>::infinity() : cuts[s + 1];
}

// Evenly spaced cuts over the extent of the surface along `axis`.
std::vector<double> evenCuts(const TriangleMesh& surface, const Vec3& axis, int pieces)
{
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const Vec3& v : surface.vertices)
  {
    t_min = std::min(t_min, v.dot(axis));
    t_max = std::max(t_max, v.dot(axis));
  }
  std::vector<double> cuts(pieces + 1);
  for (int i = 0; i <= pieces; ++i)
    cuts[i] = t_min + (t_max - t_min) * i / pieces;
  return cuts;
}
}  // namespace

std::vector<std::vector<Eigen::Vector3d>> gridPoints(const TriangleMesh& surface, const Eigen::Vector3d& u_in,
                                                     const std::vector<double>& cuts_u, const Eigen::Vector3d& v_in,
                                                     const std::vector<double>& cuts_v)
{
  const Vec3 u = u_in.normalized(), v = v_in.normalized();
  const int nu = static_cast<int>(cuts_u.size()) - 1, nv = static_cast<int>(cuts_v.size()) - 1;
  std::vector<Points> out(std::max(0, nu) * std::max(0, nv));
  for (const Eigen::Vector3i& tri : surface.triangles)
  {
    const Points poly = {surface.vertices[tri[0]], surface.vertices[tri[1]], surface.vertices[tri[2]]};
    for (int i = 0; i < nu; ++i)
    {
      double a, b;
      pieceBounds(cuts_u, i, a, b);
      const Points strip = clipToRange(poly, u, a, b);
      for (int j = 0; j < nv && !strip.empty(); ++j)
      {
        double c, d;
        pieceBounds(cuts_v, j, c, d);
        const Points cell = clipToRange(strip, v, c, d);
        out[i * nv + j].insert(out[i * nv + j].end(), cell.begin(), cell.end());
      }
    }
  }
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> slabPoints(const TriangleMesh& surface, const Eigen::Vector3d& axis,
                                                     const std::vector<double>& cuts)
{
  // A grid of one cell across the second direction: that cell is unbounded, nothing is clipped.
  return gridPoints(surface, axis, cuts, axis, {0.0, 0.0});
}

std::vector<Primitive> fitGrid(const TriangleMesh& surface, const Eigen::Vector3d& u, int nu, const Eigen::Vector3d& v,
                               int nv, bool minimise_volume)
{
  if (surface.vertices.empty())
    throw std::invalid_argument("fitGrid: empty surface");
  nu = std::max(1, nu);
  nv = std::max(1, nv);
  const std::vector<Points> cells =
      gridPoints(surface, u, evenCuts(surface, u.normalized(), nu), v, evenCuts(surface, v.normalized(), nv));
  // Each cell is a prism unbounded along u x v: its capsule may lie along any direction, the
  // prism's one and the two cut normals are candidates besides the cell's principal axes.
  const std::vector<Vec3> hints = {u, v, u.cross(v)};
  std::vector<Primitive> out;
  for (const Points& cell : cells)
    if (!cell.empty())
      out.push_back(fitPoints(cell, TriangleMesh{}, hints, true, minimise_volume));
  return out;
}

std::vector<Primitive> fitSplit(const TriangleMesh& surface, const Eigen::Vector3d& axis_in, int pieces,
                                std::vector<std::vector<Eigen::Vector3d>>* piece_points, bool minimise_volume)
{
  if (surface.vertices.empty())
    throw std::invalid_argument("fitSplit: empty surface");
  const Vec3 axis = axis_in.normalized();
  pieces = std::max(1, pieces);
  std::vector<double> cuts = evenCuts(surface, axis, pieces);
  const double t_min = cuts.front(), t_max = cuts.back();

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

}  // namespace self_collision_avoidance
