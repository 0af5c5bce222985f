// A surface cut by planes across an axis into slabs, one capsule per slab (see capsule_fit.h,
// slabPoints and fitSplit).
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
}  // namespace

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
        piece = clipToHalfSpace(piece, axis, a, -1.0);
      if (!piece.empty() && std::isfinite(b) && hi > b)
        piece = clipToHalfSpace(piece, axis, b, 1.0);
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

}  // namespace self_collision_avoidance
