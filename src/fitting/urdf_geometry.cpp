// The geometry elements of a URDF's links as shapes (see capsule_fit.h, collectGeometry).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <urdf_model/model.h>

#include <Eigen/Geometry>

#include <exception>
#include <optional>

namespace self_collision_avoidance
{
using namespace fitting_detail;

namespace
{
// A <collision> or <visual> element.
struct Element
{
  std::string kind;
  urdf::Pose origin;
  urdf::GeometrySharedPtr geometry;
};

bool anyCollision(const urdf::ModelInterface& urdf, const std::vector<std::string>& link_names)
{
  for (const std::string& name : link_names)
  {
    const urdf::LinkConstSharedPtr link = urdf.getLink(name);
    if (link && (link->collision || !link->collision_array.empty()))
      return true;
  }
  return false;
}

// The elements of one kind: urdfdom's array of them, else its single one.
template <typename ElementPtr>
std::vector<Element> elementsOf(const char* kind, const std::vector<ElementPtr>& array, const ElementPtr& single)
{
  std::vector<Element> elements;
  for (const ElementPtr& e : array)
    if (e)
      elements.push_back({kind, e->origin, e->geometry});
  if (elements.empty() && single)
    elements.push_back({kind, single->origin, single->geometry});
  return elements;
}

// The elements a link is fitted to: its collision elements, else its visual ones where
// `use_visual` (noted in `geometry`).
std::vector<Element> fittedElements(const urdf::Link& link, bool use_visual, LinkGeometry& geometry)
{
  std::vector<Element> elements = elementsOf("collision", link.collision_array, link.collision);
  if (!elements.empty())
    return elements;
  const std::vector<Element> visual = elementsOf("visual", link.visual_array, link.visual);
  if (use_visual)
  {
    elements = visual;
    geometry.from_visual = !elements.empty();
  }
  else
  {
    geometry.ignored_visual = !visual.empty();
  }
  return elements;
}

Eigen::Isometry3d elementPose(const urdf::Pose& o)
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vec3(o.position.x, o.position.y, o.position.z);
  pose.linear() =
      Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).normalized().toRotationMatrix();
  return pose;
}

// The mesh of a <mesh> element, welded and scaled; nothing (and a message in `errors`) if it
// cannot be read or has no triangles.
std::optional<TriangleMesh> readMesh(const urdf::Mesh& mesh, const std::string& where, const MeshLoader& loader,
                                     std::vector<std::string>& errors)
{
  TriangleMesh triangles;
  try
  {
    triangles = loader(mesh.filename);
  }
  catch (const std::exception& ex)
  {
    errors.push_back(where + ": mesh '" + mesh.filename + "': " + ex.what());
    return std::nullopt;
  }
  triangles = weldVertices(triangles);
  if (triangles.triangles.empty())
  {
    errors.push_back(where + ": mesh '" + mesh.filename + "': no triangles");
    return std::nullopt;
  }
  const Vec3 scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  for (Vec3& v : triangles.vertices)
    v = v.cwiseProduct(scale);
  return triangles;
}

// The shape of one element; nothing (and a message in `errors`) if it cannot be read.
std::optional<Shape> readShape(const Element& e, const std::string& where, const MeshLoader& loader,
                               std::vector<std::string>& errors)
{
  if (!e.geometry)
  {
    errors.push_back(where + ": no geometry");
    return std::nullopt;
  }
  Shape shape;
  shape.pose = elementPose(e.origin);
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
      std::optional<TriangleMesh> triangles = readMesh(*mesh, where, loader, errors);
      if (!triangles)
        return std::nullopt;
      shape.mesh = std::move(*triangles);
      break;
    }
    default:
      errors.push_back(where + ": unknown geometry type");
      return std::nullopt;
  }
  if (!ok)
  {
    errors.push_back(where + ": " + shape.source + " with a zero or negative size");
    return std::nullopt;
  }
  return shape;
}

LinkGeometry linkGeometry(const std::string& name, const urdf::Link& link, bool use_visual, const MeshLoader& loader)
{
  LinkGeometry geometry;
  geometry.link = name;
  const std::vector<Element> elements = fittedElements(link, use_visual, geometry);
  for (std::size_t i = 0; i < elements.size(); ++i)
  {
    const std::string where = elements[i].kind + "[" + std::to_string(i) + "]";
    if (std::optional<Shape> shape = readShape(elements[i], where, loader, geometry.errors))
      geometry.shapes.push_back(std::move(*shape));
  }
  return geometry;
}
}  // namespace

std::vector<LinkGeometry> collectGeometry(const urdf::ModelInterface& urdf, const std::vector<std::string>& link_names,
                                          const MeshLoader& loader, bool per_link_visual_fallback)
{
  const bool use_visual = per_link_visual_fallback || !anyCollision(urdf, link_names);
  std::vector<LinkGeometry> out;
  for (const std::string& name : link_names)
  {
    const urdf::LinkConstSharedPtr link = urdf.getLink(name);
    if (link)
      out.push_back(linkGeometry(name, *link, use_visual, loader));
  }
  return out;
}

}  // namespace self_collision_avoidance
