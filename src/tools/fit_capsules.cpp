// fit_capsules: a complete robot YAML (config/<robot>.yaml) fitted from a URDF's geometry.
//
//   rosrun self_collision_avoidance fit_capsules URDF [--effector LINK ...] [--out FILE]
//
// Per link with geometry (its <collision>, else <visual> where the URDF has no collision at all)
// one coarse primitive and up to N fine ones that contain it (include/.../capsule_fit.h), with
// the fit metrics as comments; exclusions (adjacent, rigid, and the pairs random configurations
// find ALWAYS in contact, seed and count printed); the effectors (the tips of the two longest
// chains from the trunk, or --effector); a rest posture clear of the yellow zone; and the gain
// sections of a template robot YAML (default: the package's config/humanoid.yaml) with their
// joint names mapped to this robot. The result is loaded with the core's parsers before it is
// written; a config that would not load is an error (exit 1).
//
// Bad geometry (a missing mesh file, an unsupported format, an element without geometry) is
// reported per link on stderr and in the YAML; the other links are still fitted.
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <ros/package.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdlib.h>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
constexpr double kPi = 3.14159265358979323846;

const char* kUsage =
    "usage: fit_capsules URDF [--effector LINK ...] [--out FILE] [options]\n"
    "  Fits the two-layer capsule model (coarse + fine) to the URDF's collision geometry (visual\n"
    "  geometry if the URDF has no collision geometry at all) and writes a complete robot YAML\n"
    "  (stdout without --out).\n"
    "options:\n"
    "  --effector LINK      effector frame (repeat for several); default: the tips of the two\n"
    "                       longest chains from the trunk\n"
    "  --out FILE           write the YAML here (default: stdout)\n"
    "  --template FILE      robot YAML whose gain sections are copied (default: the package's\n"
    "                       config/humanoid.yaml)\n"
    "  --template-urdf FILE the template's URDF (default: urdf/<name>.urdf next to its config/)\n"
    "  --samples N          random configurations for the always-in-contact test (default 2000)\n"
    "  --seed S             their seed (default 1)\n"
    "  --max-fine-trunk N   fine primitives of the trunk links (default 10, paper Section II)\n"
    "  --max-fine-limb N    fine primitives of every other link (default 3)\n"
    "  --fine-tolerance X   a split must lower the volume by more than X (default 0.05)\n"
    "  --warn-ratio X       warn where coarse volume / geometry volume exceeds X (default 3)\n"
    "  --rest-margin M      rest posture clearance beyond the yellow zone, m (default 0.01)\n"
    "  --visual-fallback    use <visual> of every link without <collision>\n"
    "  --minimise-volume    capsule radius of least volume instead of the thinnest capsule\n";

struct Options
{
  std::string command_line;  // for the header of the written file
  std::string urdf;
  std::vector<std::string> effectors;
  std::string out;
  std::string template_yaml;
  std::string template_urdf;
  int samples = 2000;
  std::uint32_t seed = 1;
  int max_fine_trunk = 10;
  int max_fine_limb = 3;
  double fine_tolerance = 0.05;
  double warn_ratio = 3.0;
  double rest_margin = 0.01;
  bool visual_fallback = false;
  bool minimise_volume = false;
};

class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

// A number option's value (`whole`: a count or a seed); a bad one is a usage error (the tool
// prints its usage).
double parseNumber(const std::string& flag, const std::string& text, double lo, double hi, bool whole = false)
{
  try
  {
    return whole ? sca::parseWholeNumberArgument(flag, text, lo, hi) : sca::parseNumberArgument(flag, text, lo, hi);
  }
  catch (const sca::ConfigError& e)
  {
    throw UsageError(e.what());
  }
}

Options parseArguments(int argc, char** argv)
{
  Options o;
  std::vector<std::string> args;
  o.command_line = "fit_capsules";
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    // Arguments rosrun/roslaunch may add (__name:=, __log:=) are not ours.
    if (a.rfind("__", 0) == 0 && a.find(":=") != std::string::npos)
      continue;
    args.push_back(a);
    o.command_line += " " + a;
  }
  auto value = [&](std::size_t& i) -> std::string {
    if (i + 1 >= args.size())
      throw UsageError(args[i] + ": needs a value");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help")
      throw UsageError("");
    else if (a == "--effector")
    {
      o.effectors.push_back(value(i));
      // --effector A B C: every following non-option is another frame.
      while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0 && !o.urdf.empty())
        o.effectors.push_back(args[++i]);
    }
    else if (a == "--out")
      o.out = value(i);
    else if (a == "--template")
      o.template_yaml = value(i);
    else if (a == "--template-urdf")
      o.template_urdf = value(i);
    else if (a == "--samples")
      o.samples = static_cast<int>(parseNumber(a, value(i), 1, 1e7, true));
    else if (a == "--seed")
      o.seed = static_cast<std::uint32_t>(parseNumber(a, value(i), 0, 4294967295.0, true));
    else if (a == "--max-fine-trunk")
      o.max_fine_trunk = static_cast<int>(parseNumber(a, value(i), 1, sca::kMaxFinePrimitives, true));
    else if (a == "--max-fine-limb")
      o.max_fine_limb = static_cast<int>(parseNumber(a, value(i), 1, sca::kMaxFinePrimitives, true));
    else if (a == "--fine-tolerance")
      o.fine_tolerance = parseNumber(a, value(i), 0, 10);
    else if (a == "--warn-ratio")
      o.warn_ratio = parseNumber(a, value(i), 1, 1e6);
    else if (a == "--rest-margin")
      o.rest_margin = parseNumber(a, value(i), 0, 1);
    else if (a == "--visual-fallback")
      o.visual_fallback = true;
    else if (a == "--minimise-volume")
      o.minimise_volume = true;
    else if (a.rfind("--", 0) == 0)
      throw UsageError("unknown option " + a);
    else if (o.urdf.empty())
      o.urdf = a;
    else
      throw UsageError("unexpected argument '" + a + "' (the URDF is '" + o.urdf + "')");
  }
  if (o.urdf.empty())
    throw UsageError("no URDF given");
  return o;
}

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot read the file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string directoryOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// A path inside this package as package://self_collision_avoidance/..., so that a written file
// does not name the machine it was made on; any other path as it is.
std::string packagePath(const std::string& path)
{
  const std::string package = ros::package::getPath("self_collision_avoidance");
  if (package.empty())
    return path;
  if (path.rfind(package + "/", 0) == 0)
    return "package://self_collision_avoidance/" + path.substr(package.size() + 1);
  // The package directory of a workspace may link its entries one by one to the repository:
  // compare real paths, the package's root being where its package.xml really is.
  char resolved_path[PATH_MAX], resolved_manifest[PATH_MAX];
  if (!realpath(path.c_str(), resolved_path) || !realpath((package + "/package.xml").c_str(), resolved_manifest))
    return path;
  const std::string p = resolved_path, manifest = resolved_manifest;
  const std::string root = manifest.substr(0, manifest.find_last_of('/') + 1);
  return p.rfind(root, 0) == 0 ? "package://self_collision_avoidance/" + p.substr(root.size()) : path;
}

std::string lower(std::string s)
{
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Meshes

// package://pkg/path (roslib's package lookup), file:///abs/path, or a path (relative to the URDF).
std::string resolveMeshPath(const std::string& uri, const std::string& urdf_dir)
{
  const std::string package_prefix = "package://";
  const std::string file_prefix = "file://";
  if (uri.rfind(package_prefix, 0) == 0)
  {
    const std::string rest = uri.substr(package_prefix.size());
    const std::size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string package_dir = ros::package::getPath(package);
    if (package_dir.empty())
      throw std::runtime_error("package '" + package + "' not found (is it on ROS_PACKAGE_PATH?)");
    return package_dir + (slash == std::string::npos ? "" : rest.substr(slash));
  }
  if (uri.rfind(file_prefix, 0) == 0)
    return uri.substr(file_prefix.size());
  if (!uri.empty() && uri[0] == '/')
    return uri;
  return urdf_dir + "/" + uri;
}

void collectTriangles(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, sca::TriangleMesh& out)
{
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m)
  {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
    {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3)
        out.triangles.emplace_back(offset + static_cast<int>(mesh->mFaces[f].mIndices[0]),
                                   offset + static_cast<int>(mesh->mFaces[f].mIndices[1]),
                                   offset + static_cast<int>(mesh->mFaces[f].mIndices[2]));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collectTriangles(scene, node->mChildren[c], transform, out);
}

// STL, COLLADA and Wavefront OBJ through assimp, in the file's units (COLLADA: assimp applies
// its <unit>; its <up_axis> is ignored, as ROS tools treat the mesh frame as the link frame).
sca::TriangleMesh loadMesh(const std::string& uri, const std::string& urdf_dir)
{
  const std::string path = resolveMeshPath(uri, urdf_dir);
  const std::size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot));
  if (ext != ".stl" && ext != ".dae" && ext != ".obj")
    throw std::runtime_error("unsupported mesh format '" + (ext.empty() ? std::string("(no extension)") : ext) +
                             "' (supported: .stl, .dae, .obj)");
  if (!std::ifstream(path))
    throw std::runtime_error("cannot open '" + path + "'");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw std::runtime_error("cannot read '" + path + "': " + importer.GetErrorString());
  sca::TriangleMesh mesh;
  collectTriangles(scene, scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.triangles.empty())
    throw std::runtime_error("'" + path + "' has no triangles");
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string num(double v, int digits = 4)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
  // Trim trailing zeros (0.1200 -> 0.12, 0.0000 -> 0).
  if (s.find('.') != std::string::npos)
  {
    while (!s.empty() && s.back() == '0')
      s.pop_back();
    if (!s.empty() && s.back() == '.')
      s.pop_back();
  }
  if (s == "-0")
    s = "0";
  return s;
}

constexpr int kDigits = 4;  // 0.1 mm
constexpr double kQuantum = 1e-4;

double roundTo(double v) { return std::round(v / kQuantum) * kQuantum; }

// Rounded to 0.1 mm for the file, outwards: the written primitive contains the fitted one (the
// end points move by at most e, so the radius grows by e and is then rounded up; "up" tolerates
// 1e-9 m, far below the 1e-6 m the tests allow, so that 0.07 + rounding noise stays 0.07).
sca::Primitive rounded(const sca::Primitive& p)
{
  sca::Primitive r = p;
  r.a = p.a.unaryExpr(&roundTo);
  r.b = p.is_sphere ? r.a : Eigen::Vector3d(p.b.unaryExpr(&roundTo));
  const double moved = std::max((r.a - p.a).norm(), (r.b - p.b).norm());
  r.radius = std::ceil((p.radius + moved) / kQuantum - 1e-5) * kQuantum;
  r.is_sphere = p.is_sphere || r.a == r.b;
  if (r.is_sphere)
    r.b = r.a;
  return r;
}

// Grows `outer` until it contains `inner` (both capsules: the balls at inner's ends).
sca::Primitive grownToContain(sca::Primitive outer, const sca::Primitive& inner)
{
  for (const Eigen::Vector3d& c : {inner.a, inner.b})
  {
    const double excess = sca::primitiveSignedDistance(outer, c) + inner.radius;
    if (excess > 0.0)
      outer.radius = std::ceil((outer.radius + excess) / kQuantum - 1e-5) * kQuantum;
  }
  return outer;
}

std::string vec(const Eigen::Vector3d& v)
{
  return "[" + num(v.x(), kDigits) + ", " + num(v.y(), kDigits) + ", " + num(v.z(), kDigits) + "]";
}

std::string primitiveYaml(const sca::Primitive& p)
{
  if (p.is_sphere)
    return "{type: sphere, center: " + vec(p.a) + ", radius: " + num(p.radius, kDigits) + "}";
  return "{type: capsule, a: " + vec(p.a) + ", b: " + vec(p.b) + ", radius: " + num(p.radius, kDigits) + "}";
}

std::string metricsComment(const sca::FitMetrics& m)
{
  std::ostringstream s;
  if (std::isfinite(m.geometry_volume) && m.geometry_volume > 0.0)
    s << "volume " << num(m.volumeRatio(), 2) << " x geometry";
  else
    s << "volume " << num(m.primitive_volume * 1e3, 3) << " dm^3 (geometry volume unknown: open mesh)";
  if (m.volume_estimated)
    s << " (Monte Carlo)";
  s << ", max protrusion " << num(m.max_protrusion * 1e3, 1) << " mm";
  return s.str();
}

std::string shapeKinds(const sca::LinkGeometry& g)
{
  static const char* const kNames[][2] = {{"sphere", "spheres"}, {"box", "boxes"}, {"cylinder", "cylinders"}, {"mesh", "meshes"}};
  int count[4] = {0, 0, 0, 0};
  for (const sca::Shape& s : g.shapes)
    ++count[static_cast<int>(s.type)];
  std::string out;
  for (int k = 0; k < 4; ++k)
    if (count[k] > 0)
      out += (out.empty() ? "" : ", ") + std::to_string(count[k]) + " " + kNames[k][count[k] > 1 ? 1 : 0];
  return out;
}

// A joint value for the file: rounded to 0.1 mrad (or 0.1 mm), inside the limits.
std::string jointValue(double q, const sca::Dof& dof)
{
  double r = roundTo(q);
  if (r > dof.upper)
    r = std::floor(dof.upper / kQuantum) * kQuantum;
  if (r < dof.lower)
    r = std::ceil(dof.lower / kQuantum) * kQuantum;
  return num(r, kDigits);
}

// ---------------------------------------------------------------------------------------------
// Template sections

// Top-level sections of a YAML text: name -> text (with the comment block just above it).
struct Section
{
  std::string name;
  std::string text;
};

std::vector<Section> splitSections(const std::string& yaml)
{
  std::vector<Section> sections;
  std::istringstream in(yaml);
  std::string line;
  std::string pending_comments;  // comment/blank lines not yet attached
  const std::regex top_key("^([A-Za-z_][A-Za-z0-9_]*)\\s*:.*");
  std::smatch m;
  while (std::getline(in, line))
  {
    if (std::regex_match(line, m, top_key))
    {
      sections.push_back({m[1].str(), pending_comments + line + "\n"});
      pending_comments.clear();
    }
    else if (line.empty() || line[0] == '#')
    {
      // A comment at column 0 after a section's body belongs to whatever comes next.
      pending_comments += line + "\n";
    }
    else if (!sections.empty())
    {
      sections.back().text += pending_comments + line + "\n";
      pending_comments.clear();
    }
  }
  return sections;
}

std::string regexEscape(const std::string& s)
{
  static const std::regex special("[.^$|()\\[\\]{}*+?\\\\]");
  return std::regex_replace(s, special, "\\$&");
}

int indentation(const std::string& line)
{
  int n = 0;
  while (n < static_cast<int>(line.size()) && line[n] == ' ')
    ++n;
  return n;
}

// Renames joint names (whole words) and drops the ones this robot does not have: a block map
// entry `name: ...` (with its children) is commented out, a flow-sequence item removed. Notes
// what it did.
std::string adaptSection(const std::string& text, const std::map<std::string, std::string>& rename,
                         const std::set<std::string>& drop, const std::string& robot, std::vector<std::string>& notes)
{
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
      lines.push_back(line);
  }
  for (const std::string& name : drop)
  {
    const std::string w = regexEscape(name);
    const std::regex block_key("^(\\s*)" + w + "\\s*:.*$");
    const std::regex flow_item_first("\\[\\s*" + w + "\\s*,\\s*");
    const std::regex flow_item("\\s*,\\s*" + w + "(?=\\s*[\\],])");
    const std::regex flow_only("\\[\\s*" + w + "\\s*\\]");
    for (std::size_t i = 0; i < lines.size(); ++i)
    {
      std::string& line = lines[i];
      if (!line.empty() && line[indentation(line)] == '#')
        continue;
      if (std::regex_match(line, block_key))
      {
        const int indent = indentation(line);
        notes.push_back("dropped '" + name + "' (not a DOF of " + robot + "): " + line.substr(indent));
        line = std::string(indent, ' ') + "# (no DOF '" + name + "' in " + robot + ") " + line.substr(indent);
        for (std::size_t k = i + 1; k < lines.size() && indentation(lines[k]) > indent && !lines[k].empty(); ++k)
          lines[k] = std::string(indent, ' ') + "# " + lines[k].substr(indent);
        continue;
      }
      const std::string before = line;
      line = std::regex_replace(line, flow_only, "[]");
      line = std::regex_replace(line, flow_item_first, "[");
      line = std::regex_replace(line, flow_item, "");
      if (line != before)
        notes.push_back("dropped '" + name + "' (not a DOF of " + robot + ") from: " + before.substr(indentation(before)));
    }
  }
  std::string out;
  for (std::string line : lines)
  {
    const std::size_t hash = line.find('#');
    std::string code = hash == std::string::npos ? line : line.substr(0, hash);
    const std::string comment = hash == std::string::npos ? "" : line.substr(hash);
    // Two-pass renaming through placeholders so that a swap (a -> b, b -> a) works.
    int k = 0;
    for (const auto& r : rename)
      code = std::regex_replace(code, std::regex("\\b" + regexEscape(r.first) + "\\b"), "@@" + std::to_string(k++) + "@@");
    k = 0;
    for (const auto& r : rename)
      code = std::regex_replace(code, std::regex("@@" + std::to_string(k++) + "@@"), r.second);
    out += code + comment + "\n";
  }
  return out;
}

// The planar walking DOFs of a robot (what the motion control's `walking.dofs` names): the DOFs
// nearest the root that move every link with a segment, prismatic along the root's x and y and
// revolute about its z.
struct WalkingDofs
{
  int x = -1, y = -1, yaw = -1;
};

WalkingDofs findWalkingDofs(const sca::KinematicModel& model, const std::vector<int>& segment_links)
{
  WalkingDofs w;
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(state.q, state);
  for (const sca::Joint& j : model.joints())  // parent before child: nearest the root first
  {
    if (j.dof < 0)
      continue;
    bool moves_all = !segment_links.empty();
    for (int l : segment_links)
      moves_all = moves_all && model.dofMovesLink(j.dof, l);
    if (!moves_all)
      continue;
    const int index = static_cast<int>(&j - &model.joints()[0]);
    const Eigen::Vector3d axis = state.joint_axes[index];
    const sca::JointType type = model.dofs()[j.dof].type;
    if (type == sca::JointType::Prismatic && std::abs(axis.x()) > 0.999 && w.x < 0)
      w.x = j.dof;
    else if (type == sca::JointType::Prismatic && std::abs(axis.y()) > 0.999 && w.y < 0)
      w.y = j.dof;
    else if (type != sca::JointType::Prismatic && std::abs(axis.z()) > 0.999 && w.yaw < 0)
      w.yaw = j.dof;
  }
  return w;
}

// What a DOF is for, in terms two robots share: "walking x|y|yaw", or for the DOFs that move the
// trunk (the virtual upper-body DOFs of the humanoid, the waist of another robot) "trunk
// <prismatic|revolute> <x|y|z>" by the root-frame axis at the zero posture. Arm, head and leg
// DOFs get no role (their names are the robot's own business). Used to carry per-DOF gains of a
// template robot over to a new one.
std::vector<std::string> dofRoles(const sca::KinematicModel& model, const WalkingDofs& walking)
{
  std::vector<std::string> roles(model.dofCount());
  const int trunk = sca::findTrunkLink(model);
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(state.q, state);
  for (std::size_t j = 0; j < model.joints().size(); ++j)
  {
    const sca::Joint& joint = model.joints()[j];
    const int d = joint.dof;
    if (d < 0)
      continue;
    if (d == walking.x)
      roles[d] = "walking x";
    else if (d == walking.y)
      roles[d] = "walking y";
    else if (d == walking.yaw)
      roles[d] = "walking yaw";
    else if (trunk >= 0 && model.dofMovesLink(d, trunk))
    {
      const Eigen::Vector3d axis = state.joint_axes[j].cwiseAbs();
      int k = 0;
      if (axis.maxCoeff(&k) > 0.99)
        roles[d] = std::string("trunk ") + (model.dofs()[d].type == sca::JointType::Prismatic ? "prismatic " : "revolute ") +
                   "xyz"[k];
    }
  }
  return roles;
}

std::string pairName(const sca::CapsuleModel& c, const sca::SegmentPair& p)
{
  return "[" + c.segments[p.a].link + ", " + c.segments[p.b].link + "]";
}

int run(const Options& o)
{
  const auto t0 = std::chrono::steady_clock::now();
  const std::string urdf_text = readFile(o.urdf);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_text);
  if (!urdf)
    throw std::runtime_error(o.urdf + ": not a valid URDF (urdfdom could not parse it)");
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf_text);
  const std::string urdf_dir = directoryOf(o.urdf);

  // --- Geometry and fits -------------------------------------------------------------------
  const std::vector<sca::LinkGeometry> geometry = sca::collectGeometry(
      *urdf, model.linkNames(), [&](const std::string& uri) { return loadMesh(uri, urdf_dir); }, o.visual_fallback);
  const std::vector<int> trunk = sca::trunkChain(model);
  std::vector<sca::Segment> segments;
  std::map<std::string, std::string> link_comments;  // YAML comment lines per link
  std::vector<std::string> header_notes;
  std::vector<std::string> no_geometry, ignored_visual;
  int warnings = 0;
  for (const sca::LinkGeometry& g : geometry)
  {
    for (const std::string& e : g.errors)
    {
      std::cerr << "fit_capsules: link '" << g.link << "': " << e << (g.shapes.empty() ? "; no segment" : "; element skipped")
                << "\n";
      header_notes.push_back("link " + g.link + ": " + e + (g.shapes.empty() ? "; no segment" : "; element skipped"));
    }
    if (g.shapes.empty())
    {
      if (g.ignored_visual)
        ignored_visual.push_back(g.link);
      else if (g.errors.empty())
        no_geometry.push_back(g.link);
      continue;
    }
    sca::LinkFitOptions fit_options;
    const bool is_trunk = std::find(trunk.begin(), trunk.end(), model.linkIndex(g.link)) != trunk.end();
    fit_options.max_fine = is_trunk ? o.max_fine_trunk : o.max_fine_limb;
    fit_options.fine_tolerance = o.fine_tolerance;
    fit_options.minimise_volume = o.minimise_volume;
    const sca::LinkFit fit = sca::fitLink(g.shapes, fit_options);
    sca::Segment s;
    s.link = g.link;
    s.link_index = model.linkIndex(g.link);
    s.fine.clear();
    for (const sca::Primitive& f : fit.fine)
      s.fine.push_back(rounded(f));
    s.coarse = rounded(fit.coarse);
    for (const sca::Primitive& f : s.fine)
      s.coarse = grownToContain(s.coarse, f);
    std::ostringstream c;
    c << "    # " << (g.from_visual ? "visual" : "collision") << ": " << shapeKinds(g)
      << (g.errors.empty() ? "" : " (" + std::to_string(g.errors.size()) + " element(s) unreadable)")
      << (is_trunk ? "; trunk link" : "") << "\n";
    c << "    # coarse: " << metricsComment(fit.coarse_metrics) << "\n";
    c << "    # fine (" << fit.fine.size() << "): " << metricsComment(fit.fine_metrics) << "\n";
    const double ratio = fit.coarse_metrics.volumeRatio();
    if (std::isfinite(ratio) && ratio > o.warn_ratio)
    {
      ++warnings;
      c << "    # WARNING: the coarse primitive is " << num(ratio, 1) << " x the geometry volume (> " << num(o.warn_ratio, 1)
        << "): the coarse layer refines this link often; check its geometry\n";
      std::cerr << "fit_capsules: warning: link '" << g.link << "': coarse primitive " << num(ratio, 1)
                << " x the geometry volume\n";
    }
    link_comments[g.link] = c.str();
    segments.push_back(s);
  }
  // A link with mass but no geometry is worth a line of its own; massless ones are frames.
  std::string frames;
  for (const std::string& l : no_geometry)
  {
    const urdf::LinkConstSharedPtr link = urdf->getLink(l);
    if (link && link->inertial && link->inertial->mass > 0.0)
      std::cerr << "fit_capsules: link '" << l << "': no collision or visual geometry (it has mass); no segment\n";
    else
      frames += (frames.empty() ? "" : ", ") + l;
  }
  if (!frames.empty())
    std::cerr << "fit_capsules: links without geometry or mass (frames), no segment: " << frames << "\n";
  for (const std::string& l : ignored_visual)
    std::cerr << "fit_capsules: link '" << l << "': visual geometry only, not used (the URDF has collision "
              << "geometry elsewhere; --visual-fallback uses it); no segment\n";
  if (segments.size() < 2)
    throw std::runtime_error("fewer than two links with usable geometry: nothing to check");

  // --- Template ----------------------------------------------------------------------------
  std::string template_yaml = o.template_yaml;
  if (template_yaml.empty())
  {
    const std::string package = ros::package::getPath("self_collision_avoidance");
    if (package.empty())
      throw std::runtime_error("package self_collision_avoidance not found (ROS_PACKAGE_PATH); give --template");
    template_yaml = package + "/config/humanoid.yaml";
  }
  const std::string template_text = readFile(template_yaml);
  const YAML::Node template_root = sca::loadYamlFile(template_yaml);
  // The zones (paper Section V) are the template's, like the gains: the package keeps its
  // defaults in config/humanoid.yaml only.
  sca::Zones zones;
  try
  {
    zones = sca::parseZones(sca::requireNode(template_root, "zones", ""), "zones");
  }
  catch (const sca::ConfigError& e)
  {
    throw std::runtime_error("template " + template_yaml + ": " + e.what());
  }

  // --- Pairs -------------------------------------------------------------------------------
  sca::CapsuleModel capsules = sca::makeCapsuleModel(model, segments);
  const std::vector<sca::SegmentPair> adjacent = capsules.excluded;
  const std::vector<sca::SegmentPair> rigid = sca::rigidPairs(model, capsules);
  auto isIn = [](const std::vector<sca::SegmentPair>& list, const sca::SegmentPair& p) {
    return std::any_of(list.begin(), list.end(), [&](const sca::SegmentPair& q) { return q.a == p.a && q.b == p.b; });
  };
  sca::CapsuleModel moving = capsules;  // the pairs whose distance changes
  moving.pairs.clear();
  for (const sca::SegmentPair& p : capsules.pairs)
    if (!isIn(rigid, p))
      moving.pairs.push_back(p);
  const sca::ContactSampling sampling = sca::sampleContacts(model, moving, zones, o.samples, o.seed);
  std::vector<sca::SegmentPair> always_contact, always_yellow;
  for (std::size_t i = 0; i < moving.pairs.size(); ++i)
  {
    if (sampling.contact_count[i] == sampling.samples)
      always_contact.push_back(moving.pairs[i]);
    else if (sampling.yellow_count[i] == sampling.samples)
      always_yellow.push_back(moving.pairs[i]);
  }
  std::cerr << "fit_capsules: " << sampling.samples << " random configurations (seed " << sampling.seed << "): "
            << always_contact.size() << " pair(s) always in contact, excluded\n";
  sca::CapsuleModel final_model = capsules;
  final_model.pairs.clear();
  for (const sca::SegmentPair& p : capsules.pairs)
    if (!isIn(rigid, p) && !isIn(always_contact, p))
      final_model.pairs.push_back(p);
  for (const sca::SegmentPair& p : always_yellow)
  {
    ++warnings;
    std::cerr << "fit_capsules: warning: pair " << pairName(capsules, p) << " is inside the yellow zone in every one of "
              << sampling.samples << " random configurations but not always in contact: kept (the avoidance will "
              << "push it apart whenever it can)\n";
  }

  // --- Rest posture and effectors ------------------------------------------------------------
  sca::RestPostureOptions rest_options;
  rest_options.margin = o.rest_margin;
  rest_options.seed = o.seed;
  const sca::RestPostureResult rest = sca::findRestPosture(model, final_model, zones, rest_options);
  if (!rest.clear)
  {
    ++warnings;
    std::cerr << "fit_capsules: warning: no rest posture clear of the yellow zone found (" << rest.method
              << "); the closest pair " << rest.closest_pair << " is at " << num(rest.min_distance, 4) << " m\n";
  }
  const std::vector<sca::Effector> effectors =
      o.effectors.empty() ? sca::findArmEffectors(model, rest.q) : sca::namedEffectors(model, o.effectors, rest.q);
  if (effectors.empty())
    throw std::runtime_error("no arm effectors found (no link with three movable branches); give --effector LINK");

  // --- Gain sections from the template, joint names mapped -----------------------------------
  std::string template_urdf = o.template_urdf;
  if (template_urdf.empty())
  {
    std::string stem = template_yaml.substr(template_yaml.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    template_urdf = directoryOf(template_yaml) + "/../urdf/" + stem + ".urdf";
  }
  const sca::KinematicModel template_model = sca::KinematicModel::fromUrdfString(readFile(template_urdf));
  std::vector<int> segment_links;
  for (const sca::Segment& s : segments)
    segment_links.push_back(s.link_index);
  const WalkingDofs walking = findWalkingDofs(model, segment_links);
  // The template's walking DOFs are the ones its motion control names.
  WalkingDofs template_walking;
  const YAML::Node walking_names = template_root["motion_control"]["walking"]["dofs"];
  if (walking_names && walking_names.IsMap())
  {
    auto dofOf = [&](const char* key) {
      return walking_names[key] && walking_names[key].IsScalar() ? template_model.dofIndex(walking_names[key].Scalar()) : -1;
    };
    template_walking.x = dofOf("x");
    template_walking.y = dofOf("y");
    template_walking.yaw = dofOf("yaw");
  }
  const std::vector<std::string> roles = dofRoles(model, walking);
  const std::vector<std::string> template_roles = dofRoles(template_model, template_walking);
  std::map<std::string, std::string> rename;
  std::set<std::string> drop;
  std::set<std::string> taken;  // DOFs of this robot already named by the template
  std::vector<std::string> template_notes;
  for (const sca::Dof& d : template_model.dofs())
    if (model.dofIndex(d.name) >= 0)
      taken.insert(d.name);
  for (int t = 0; t < template_model.dofCount(); ++t)
  {
    const std::string& name = template_model.dofs()[t].name;
    if (model.dofIndex(name) >= 0)
      continue;  // the same name here: kept as it is
    int match = -1;
    if (!template_roles[t].empty())
      for (int d = 0; d < model.dofCount() && match < 0; ++d)
        if (roles[d] == template_roles[t] && !taken.count(model.dofs()[d].name))
          match = d;
    if (match >= 0)
    {
      rename[name] = model.dofs()[match].name;
      taken.insert(model.dofs()[match].name);
      template_notes.push_back("'" + name + "' -> '" + model.dofs()[match].name + "' (the same role: " + template_roles[t] + ")");
    }
    else
      drop.insert(name);
  }
  if (walking.x < 0 || walking.y < 0 || walking.yaw < 0)
  {
    ++warnings;
    std::cerr << "fit_capsules: warning: no planar walking DOFs (prismatic x, y and revolute z at the root, moving the "
              << "whole robot) found; the motion control needs them (motion_control.walking.dofs)\n";
  }
  const std::set<std::string> robot_sections = {"zones", "segments", "exclusions", "effectors", "rest_posture"};
  std::string gains;
  for (const Section& s : splitSections(template_text))
  {
    if (robot_sections.count(s.name))
      continue;
    std::string text = adaptSection(s.text, rename, drop, urdf->getName(), template_notes);
    while (text.size() >= 2 && text.compare(text.size() - 2, 2, "\n\n") == 0)
      text.pop_back();
    while (!text.empty() && text[0] == '\n')
      text.erase(0, 1);
    gains += text + "\n";
  }

  // --- The file ----------------------------------------------------------------------------
  std::ostringstream y;
  y << "# Robot configuration of '" << urdf->getName() << "', written by fit_capsules from " << packagePath(o.urdf)
    << ":\n#   " << o.command_line << "\n"
    << "# Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component\n"
    << "# sections copied from " << packagePath(template_yaml) << ".\n"
    << "# Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are\n"
    << "# rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from\n"
    << "# the primitives' surface to the geometry (how far the model stands out of the real body).\n";
  for (const std::string& n : header_notes)
    y << "# ERROR " << n << "\n";
  if (!no_geometry.empty())
  {
    y << "# No geometry (no segment):";
    for (const std::string& l : no_geometry)
      y << " " << l;
    y << "\n";
  }
  if (!ignored_visual.empty())
  {
    y << "# Visual geometry only, not used (the URDF has collision geometry elsewhere):";
    for (const std::string& l : ignored_visual)
      y << " " << l;
    y << "\n";
  }
  y << "\n# Paper Section V (from the template).\n"
    << "zones: {warning: " << num(zones.warning_zone) << ", yellow: " << num(zones.yellow_zone)
    << ", red: " << num(zones.red_zone) << "}\n\n";
  y << "segments:\n";
  for (const sca::Segment& s : segments)
  {
    y << "  - link: " << s.link << "\n" << link_comments[s.link];
    y << "    coarse: " << primitiveYaml(s.coarse) << "\n";
    y << "    fine:\n";
    for (const sca::Primitive& f : s.fine)
      y << "      - " << primitiveYaml(f) << "\n";
  }
  y << "\n# Pairs never checked.\n";
  y << "# Adjacent (the tree path between them passes through no other segment; the loader excludes them\n"
    << "# anyway):";
  for (const sca::SegmentPair& p : adjacent)
    y << " " << pairName(capsules, p);
  y << "\nexclusions:\n";
  if (rigid.empty() && always_contact.empty())
    y << "  []\n";
  if (!rigid.empty())
    y << "  # Rigid: no DOF changes their relative pose (every joint between them is fixed), so their distance\n"
      << "  # is a constant of the design and the avoidance could not change it.\n";
  for (const sca::SegmentPair& p : rigid)
    y << "  - " << pairName(capsules, p) << "\n";
  if (!always_contact.empty())
    y << "  # In contact (fine model) in all " << sampling.samples << " random configurations within the joint limits"
      << " (seed " << sampling.seed << ").\n";
  for (const sca::SegmentPair& p : always_contact)
    y << "  - " << pairName(capsules, p) << "\n";
  for (const sca::SegmentPair& p : always_yellow)
    y << "  # WARNING: " << pairName(capsules, p) << " is inside the yellow zone in all " << sampling.samples
      << " configurations but not always in contact: checked\n";
  y << "\n# Position tasks: ";
  y << (o.effectors.empty() ? "the tips of the two longest chains from the trunk '" +
                                  (trunk.empty() ? std::string("?") : model.linkName(trunk.front())) + "'.\n"
                            : "given with --effector.\n");
  y << "effectors:\n";
  for (const sca::Effector& e : effectors)
    y << "  - {name: " << e.name << ", frame: " << e.frame << "}\n";
  y << "\n# Rest posture (the joint center of eq. 4 outside the yellow zone): " << rest.method << ".\n"
    << "# Closest checked pair there: " << rest.closest_pair << " at " << num(rest.min_distance, 4) << " m"
    << (rest.clear ? " (clear of the yellow zone + " + num(o.rest_margin, 3) + " m)" : " (NOT clear of the yellow zone)")
    << ".\n";
  y << "rest_posture:\n";
  for (int i = 0; i < model.dofCount(); ++i)
    y << "  " << model.dofs()[i].name << ": " << jointValue(rest.q[i], model.dofs()[i]) << "\n";
  y << "\n";
  if (!template_notes.empty())
  {
    y << "# The sections below are copied from " << packagePath(template_yaml) << ", joint names mapped to this robot:\n";
    for (const std::string& n : template_notes)
      y << "#   " << n << "\n";
  }
  y << gains;
  const std::string text = y.str();

  // --- It must load --------------------------------------------------------------------------
  // Loaded with the parsers the nodelets use: a config this tool writes must load as it is.
  try
  {
    const YAML::Node root = YAML::Load(text);
    const sca::RobotConfig robot = sca::parseRobotConfig(root, model);
    if (root["collision_avoidance"])
      sca::parseCollisionAvoidanceParams(root, model, robot);
    if (root["motion_control"])
      sca::parseMotionControlConfig(root["motion_control"], model, "motion_control");
    if (root["simulation"])
      sca::parseKinematicSimConfig(root["simulation"], "simulation");
  }
  catch (const std::exception& e)
  {
    if (!o.out.empty())
      std::ofstream(o.out) << text;
    throw std::runtime_error(std::string("the written config does not load: ") + e.what() +
                             (o.out.empty() ? "" : " (written anyway to " + o.out + " for inspection)"));
  }
  if (o.out.empty())
    std::cout << text;
  else
  {
    std::ofstream out(o.out);
    if (!out)
      throw std::runtime_error(o.out + ": cannot write the file");
    out << text;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "fit_capsules: " << segments.size() << " segments, " << final_model.pairs.size() << " checked pairs, "
            << rigid.size() << " rigid and " << always_contact.size() << " always-in-contact pairs excluded, "
            << effectors.size() << " effectors; " << warnings << " warning(s); " << num(seconds, 1) << " s"
            << (o.out.empty() ? "" : "; written to " + o.out) << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  Options options;
  try
  {
    options = parseArguments(argc, argv);
  }
  catch (const UsageError& e)
  {
    if (std::string(e.what()).empty())
    {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "fit_capsules: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try
  {
    return run(options);
  }
  catch (const std::exception& e)
  {
    std::cerr << "fit_capsules: error: " << e.what() << "\n";
    return 1;
  }
}
