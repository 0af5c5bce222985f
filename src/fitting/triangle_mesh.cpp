// Triangle meshes: tessellations, surface samples, volume, inside test, welding and principal
// axes (see capsule_fit.h).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace self_collision_avoidance
{
namespace fitting_detail
{
namespace
{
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
}  // namespace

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

double sphereHullScale(int n)
{
  // The hull of points on the unit sphere contains the ball of radius min_n max_v n.v =
  // cos(covering angle); the covering angle of the UV grid is at most half the diagonal of its
  // widest cell (at the equator).
  const int rings = std::max(2, n / 2);
  const double dtheta = kPi / rings, dphi = 2.0 * kPi / n;
  return 1.0 / std::cos(0.5 * std::hypot(dtheta, dphi));
}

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

bool insideMesh(const TriangleMesh& mesh, const Vec3& p)
{
  // The generalized winding number (sum of the solid angles of the triangles, Van Oosterom &
  // Strackee 1983) is 1 inside and 0 outside.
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

Eigen::Matrix3d principalAxesOf(const Eigen::Matrix3d& covariance)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k)
    axes.col(k) = eig.eigenvectors().col(2 - k);
  return axes;
}
}  // namespace fitting_detail

using namespace fitting_detail;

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
  return principalAxesOf(second / area - mean * mean.transpose());
}

}  // namespace self_collision_avoidance
