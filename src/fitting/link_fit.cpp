// The two-layer fit of one link and its metrics (see capsule_fit.h, fitLink and evaluateFit).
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
// Volumes of the primitives and of the geometry: exact where a formula exists (one primitive;
// one shape), Monte Carlo over the bounding box of the primitives (which contains the geometry)
// for unions, on the same samples for both.
void estimateVolumes(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes,
                     const LinkFitOptions& options, std::mt19937& rng, FitMetrics& m)
{
  const bool primitives_exact = primitives.size() == 1;
  const bool geometry_exact = shapes.size() == 1;
  if (primitives_exact)
    m.primitive_volume = primitiveVolume(primitives[0]);
  if (geometry_exact)
    m.geometry_volume = shapeVolume(shapes[0]);
  if (primitives_exact && geometry_exact)
    return;
  m.volume_estimated = true;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Primitive& p : primitives)
    growBounds(p, lo, hi);
  bool geometry_known = true;
  for (const Shape& s : shapes)
    if (!std::isfinite(shapeVolume(s)))
      geometry_known = false;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int in_primitives = 0, in_geometry = 0;
  for (int k = 0; k < options.volume_samples; ++k)
  {
    const Vec3 x = randomInBox(lo, hi, u, rng);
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

// Points on the surface of the union (on one primitive, not inside another): their largest
// distance to the geometry.
double maxProtrusion(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes, int samples)
{
  double protrusion = 0.0;
  for (std::size_t i = 0; i < primitives.size(); ++i)
  {
    for (const Vec3& x : samplePrimitiveSurface(primitives[i], samples))
    {
      bool covered = false;
      for (std::size_t j = 0; j < primitives.size() && !covered; ++j)
        covered = j != i && primitiveSignedDistance(primitives[j], x) < -1e-9;
      if (covered)
        continue;
      double d = std::numeric_limits<double>::infinity();
      for (const Shape& s : shapes)
        d = std::min(d, shapeDistance(s, x));
      protrusion = std::max(protrusion, d);
    }
  }
  return protrusion;
}

// Points of the geometry's surface (every vertex and random points): how far the farthest lies
// outside the primitives.
double containmentError(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes,
                        const LinkFitOptions& options, std::mt19937& rng)
{
  double error = 0.0;
  for (const Shape& s : shapes)
    for (const Vec3& x : sampleSurface(shapeSurface(s, options.resolution), options.surface_samples, rng))
      error = std::max(error, unionSignedDistance(primitives, x));
  return error;
}

// Per candidate set, how many of one common set of random points lie inside its union: the
// volume of the UNION of the pieces decides (their sum would count the overlaps at the cuts
// twice and favour one piece), and on common points the counts compare without sampling noise
// between them.
std::vector<int> unionSampleCounts(const std::vector<std::vector<Primitive>>& by_count, const LinkFitOptions& options)
{
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& set : by_count)
    for (const Primitive& p : set)
      growBounds(p, lo, hi);
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> inside(by_count.size(), 0);
  for (int n = 0; n < options.volume_samples; ++n)
  {
    const Vec3 x = randomInBox(lo, hi, u, rng);
    for (std::size_t k = 0; k < by_count.size(); ++k)
      if (unionSignedDistance(by_count[k], x) <= 0.0)
        ++inside[k];
  }
  return inside;
}

// The coarse primitive has to contain the pieces: a split whose pieces stand out sideways (e.g.
// a flat end fitted across the axis) would inflate it. Such splits are not candidates.
std::vector<bool> admissibleSplits(const std::vector<std::vector<Primitive>>& candidates, const Primitive& whole,
                                   const std::vector<Vec3>& axes, const LinkFitOptions& options)
{
  std::vector<bool> admissible(candidates.size(), true);
  for (std::size_t k = 1; k < candidates.size(); ++k)
  {
    CapsuleFitOptions around;
    around.refine_axis = false;
    around.minimise_volume = options.minimise_volume;
    around.axis_hints = axes;
    admissible[k] = primitiveVolume(fitCapsuleAroundPrimitives(candidates[k], around)) <=
                    primitiveVolume(whole) * (1.0 + options.coarse_tolerance);
  }
  return admissible;
}

// Three orthonormal directions to split a box or mesh across: `axis` (its capsule's), the
// direction of its largest extent across that (the width of a flat shape), and the third.
std::vector<Vec3> splitAxes(const Shape& s, const TriangleMesh& surface, const Vec3& axis)
{
  std::vector<Vec3> candidates;
  for (int k = 0; k < 3; ++k)
    candidates.push_back(s.type == ShapeType::Box ? Vec3(s.pose.linear().col(k))
                                                  : Vec3(surfacePrincipalAxes(surface).col(k)));
  Vec3 e1, e2;
  orthonormalBasis(axis, e1, e2);
  candidates.push_back(e1);
  candidates.push_back(e2);
  Vec3 width = e1;
  double widest = -1.0;
  for (Vec3 c : candidates)
  {
    c -= c.dot(axis) * axis;
    if (c.norm() < 1e-6)
      continue;
    c.normalize();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : surface.vertices)
    {
      lo = std::min(lo, v.dot(c));
      hi = std::max(hi, v.dot(c));
    }
    if (hi - lo > widest + 1e-12)
    {
      widest = hi - lo;
      width = c;
    }
  }
  return {axis, width, axis.cross(width)};
}

// The pieces of every split candidate, the unsplit capsule first: slabs across the capsule axis
// and across the width (cut positions optimised, fitSplit), and grids of cells across the axis
// and the width or across the width and the third direction (fitGrid), at most max_fine pieces.
std::vector<std::vector<Primitive>> splitCandidates(const TriangleMesh& surface, const Primitive& whole,
                                                    const std::vector<Vec3>& axes, int max_fine,
                                                    const LinkFitOptions& options)
{
  std::vector<std::vector<Primitive>> candidates = {{whole}};
  for (int a = 0; a < 2; ++a)
    for (int k = 2; k <= max_fine; ++k)
      candidates.push_back(fitSplit(surface, axes[a], k, nullptr, options.minimise_volume));
  for (int a = 0; a < 2; ++a)
    for (int nu = 2; 2 * nu <= max_fine; ++nu)
      for (int nv = 2; nu * nv <= max_fine; ++nv)
        candidates.push_back(fitGrid(surface, axes[a], nu, axes[a + 1], nv, options.minimise_volume));
  return candidates;
}

// The fine primitives of a box or mesh: among the admissible candidates (splitCandidates), the
// fewest pieces whose union volume is within fine_tolerance of the smallest, the smallest of
// those.
std::vector<Primitive> splitShape(const TriangleMesh& surface, const Primitive& whole, const std::vector<Vec3>& axes,
                                  int max_fine, const LinkFitOptions& options)
{
  const std::vector<std::vector<Primitive>> candidates = splitCandidates(surface, whole, axes, max_fine, options);
  const std::vector<int> inside = unionSampleCounts(candidates, options);
  const std::vector<bool> admissible = admissibleSplits(candidates, whole, axes, options);
  int best = inside[0];
  for (std::size_t k = 1; k < candidates.size(); ++k)
    if (admissible[k])
      best = std::min(best, inside[k]);
  int chosen = -1;
  for (std::size_t k = 0; k < candidates.size(); ++k)
  {
    if (!admissible[k] || inside[k] > best * (1.0 + options.fine_tolerance))
      continue;
    if (chosen < 0 || candidates[k].size() < candidates[chosen].size() ||
        (candidates[k].size() == candidates[chosen].size() && inside[k] < inside[chosen]))
      chosen = static_cast<int>(k);
  }
  return candidates[chosen];
}

// The fine primitives of one shape: the exact primitive of a cylinder or sphere, the split of a
// mesh or box. Adds the shape's axes to `hints` (candidates for the coarse axis).
std::vector<Primitive> fineOfShape(const Shape& s, int max_fine, const LinkFitOptions& options,
                                   std::vector<Vec3>& hints)
{
  const Primitive whole = primitiveFromShape(s, options.resolution, options.minimise_volume);
  if (!whole.is_sphere)
    hints.push_back(primitiveAxis(whole));
  if (s.type == ShapeType::Sphere || s.type == ShapeType::Cylinder)
    return {whole};
  const TriangleMesh surface = shapeSurface(s, options.resolution);
  const Eigen::Matrix3d principal = surfacePrincipalAxes(surface);
  for (int k = 0; k < 3; ++k)
    hints.push_back(principal.col(k));
  // Split across the shape's capsule axis (its main principal axis if that is a sphere) and its width.
  const Vec3 axis = whole.is_sphere ? Vec3(principal.col(0)) : Vec3(primitiveAxis(whole).normalized());
  return splitShape(surface, whole, splitAxes(s, surface, axis), max_fine, options);
}

// Too many: merges the two whose common capsule adds the least volume (it contains both) until
// at most max_fine are left.
void mergeDownTo(std::vector<Primitive>& fine, int max_fine, bool minimise_volume)
{
  while (static_cast<int>(fine.size()) > max_fine)
  {
    double best_gain = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 1;
    Primitive best_merged;
    for (std::size_t i = 0; i < fine.size(); ++i)
    {
      for (std::size_t j = i + 1; j < fine.size(); ++j)
      {
        CapsuleFitOptions merge;
        merge.refine_axis = false;
        merge.minimise_volume = minimise_volume;
        merge.axis_hints = {primitiveAxis(fine[i]), primitiveAxis(fine[j])};
        const Primitive merged = fitCapsuleAroundPrimitives({fine[i], fine[j]}, merge);
        const double gain = primitiveVolume(merged) - primitiveVolume(fine[i]) - primitiveVolume(fine[j]);
        if (gain < best_gain)
        {
          best_gain = gain;
          bi = i;
          bj = j;
          best_merged = merged;
        }
      }
    }
    fine.erase(fine.begin() + bj);
    fine[bi] = best_merged;
  }
}

// One primitive around the fine ones, so that coarse contains fine contains geometry and the
// coarse distance is a lower bound of the fine distance (the warning-zone test of Section II
// then never misses a pair whose fine model is closer).
Primitive coarseAround(const std::vector<Primitive>& fine, const std::vector<Vec3>& hints, bool minimise_volume)
{
  if (fine.size() == 1)
    return fine[0];
  CapsuleFitOptions coarse;
  coarse.minimise_volume = minimise_volume;
  coarse.axis_hints = hints;
  return fitCapsuleAroundPrimitives(fine, coarse);
}
}  // namespace

FitMetrics evaluateFit(const std::vector<Primitive>& primitives, const std::vector<Shape>& shapes,
                       const LinkFitOptions& options)
{
  FitMetrics m;
  std::mt19937 rng(options.seed);
  estimateVolumes(primitives, shapes, options, rng, m);
  m.max_protrusion = maxProtrusion(primitives, shapes, options.surface_samples);
  m.containment_error = containmentError(primitives, shapes, options, rng);
  return m;
}

LinkFit fitLink(const std::vector<Shape>& shapes, const LinkFitOptions& options)
{
  if (shapes.empty())
    throw std::invalid_argument("fitLink: no geometry");
  const int max_fine = std::max(1, std::min(options.max_fine, kMaxFinePrimitives));
  LinkFit fit;
  std::vector<Vec3> hints;  // the shapes' axes, candidates for the coarse axis
  for (const Shape& s : shapes)
  {
    const std::vector<Primitive> fine = fineOfShape(s, max_fine, options, hints);
    fit.fine.insert(fit.fine.end(), fine.begin(), fine.end());
  }
  mergeDownTo(fit.fine, max_fine, options.minimise_volume);
  fit.coarse = coarseAround(fit.fine, hints, options.minimise_volume);
  fit.coarse_metrics = evaluateFit({fit.coarse}, shapes, options);
  fit.fine_metrics = evaluateFit(fit.fine, shapes, options);
  return fit;
}

}  // namespace self_collision_avoidance
