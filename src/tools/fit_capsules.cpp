// fit_capsules: a complete robot YAML (config/<robot>.yaml) fitted from a URDF's geometry.
//
//   rosrun self_collision_avoidance fit_capsules URDF [--effector LINK ...] [--out FILE]
//
// Per link with geometry (its <collision>, else <visual> where the URDF has no collision at all)
// one coarse primitive and up to N fine ones that contain it (include/.../capsule_fit.h), with
// the fit metrics as comments; exclusions (adjacent, rigid, neighbours across one joint group,
// and the pairs the separation search over their path DOFs finds inseparable: never out of the
// yellow zone); a floating base as the
// virtual planar base; the effectors (the tips of the two longest chains from the trunk that are
// not legs, or --effector); the commanded DOFs (not the legs and fingers); a rest posture clear
// of the yellow zone; and the gain
// sections of a template robot YAML (default: the package's config/humanoid.yaml) with their
// joint names mapped to this robot. The result is loaded with the core's parsers before it is
// written; a config that would not load is an error (exit 1). The file's layout:
// include/.../robot_yaml.h.
//
// Bad geometry (a missing mesh file, an unsupported format, an element without geometry) is
// reported per link on stderr and in the YAML; the other links are still fitted.
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/gain_template.h>
#include <self_collision_avoidance/fitting/robot_yaml.h>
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
#include <memory>
#include <optional>
#include <cstdlib>
#include <stdlib.h>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
const char* kUsage =
    "usage: fit_capsules URDF [--effector LINK ...] [--out FILE] [options]\n"
    "  Fits the two-layer capsule model (coarse + fine) to the URDF's collision geometry (visual\n"
    "  geometry if the URDF has no collision geometry at all) and writes a complete robot YAML\n"
    "  (stdout without --out).\n"
    "options:\n"
    "  --effector LINK      effector frame (repeat for several); default: the tips of the two\n"
    "                       longest chains from the trunk. LINK:X,Y,Z: the point (m) on LINK\n"
    "                       (an arm that ends at its elbow link)\n"
    "  --out FILE           write the YAML here (default: stdout)\n"
    "  --template FILE      robot YAML whose gain sections are copied (default: the package's\n"
    "                       config/humanoid.yaml)\n"
    "  --template-urdf FILE the template's URDF (default: urdf/<name>.urdf next to its config/)\n"
    "  --samples N          random samples of the path DOFs of each pair with more than 4 of\n"
    "                       them, in the separation search (default 2000)\n"
    "  --seed S             their seed, also of the rest posture's random postures (default 1)\n"
    "  --max-fine-trunk N   fine primitives of the trunk links (default 10, paper Section II)\n"
    "  --max-fine-limb N    fine primitives of every other link (default 3)\n"
    "  --fine-tolerance X   the fewest pieces whose union volume is within X of the smallest\n"
    "                       (default 0.05)\n"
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

// --effector LINK or LINK:X,Y,Z (a point in the link's frame, m); a bad point is a usage error.
std::optional<Eigen::Vector3d> effectorPoint(const std::string& e, std::string& link)
{
  const std::size_t colon = e.find(':');
  link = e.substr(0, colon);
  if (colon == std::string::npos)
    return std::nullopt;
  std::stringstream in(e.substr(colon + 1));
  Eigen::Vector3d p;
  std::string item;
  for (int k = 0; k < 3; ++k)
  {
    if (!std::getline(in, item, ','))
      throw UsageError("--effector " + e + ": expected LINK:X,Y,Z");
    p[k] = parseNumber("--effector " + e, item, -10.0, 10.0);
  }
  if (std::getline(in, item, ','))
    throw UsageError("--effector " + e + ": expected LINK:X,Y,Z");
  return p;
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
  std::string link;
  for (const std::string& e : o.effectors)
    effectorPoint(e, link);  // refuses a bad point before any work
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
// The fit

// The URDF as urdfdom reads it (its geometry) and as the core's kinematics.
struct Robot
{
  urdf::ModelInterfaceSharedPtr urdf;
  std::string text;
  sca::KinematicModel model;
};

// A root link with mass is a body, not a world-fixed frame: the robot's base floats, and the
// model gets the paper's walking DOFs as a virtual planar base (kinematics.h, PlanarBase).
std::optional<sca::PlanarBase> floatingBase(const urdf::ModelInterface& urdf)
{
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root || !root->inertial || !(root->inertial->mass > 0.0))
    return std::nullopt;
  sca::PlanarBase base;
  auto unused = [&](std::string name) {
    while (urdf.getJoint(name) || urdf.getLink(name) || urdf.getLink(name + "_link"))
      name = "virtual_" + name;
    return name;
  };
  base.frame = urdf.getLink("odom") ? unused("odom") : "odom";
  base.x = unused("walk_x");
  base.y = unused("walk_y");
  base.yaw = unused("walk_yaw");
  return base;
}

Robot loadRobot(const std::string& path)
{
  const std::string urdf_text = readFile(path);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_text);
  if (!urdf)
    throw std::runtime_error(path + ": not a valid URDF (urdfdom could not parse it)");
  sca::ModelExtensions extensions;
  extensions.planar_base = floatingBase(*urdf);
  return Robot{urdf, urdf_text, sca::KinematicModel::fromUrdfString(urdf_text, extensions)};
}

// The standing height of a floating base: the lowest point of every segment at the rest posture
// on the ground (z = 0 of the base's frame).
double standingHeight(const sca::KinematicModel& model, const std::vector<sca::FittedSegment>& segments,
                      const Eigen::VectorXd& rest)
{
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(rest, state);
  double lowest = 0.0;
  for (const sca::FittedSegment& s : segments)
  {
    const Eigen::Isometry3d& pose = state.link_poses[static_cast<std::size_t>(s.segment.link_index)];
    for (const sca::Primitive& p : s.segment.fine)
      for (const Eigen::Vector3d& end : {p.a, p.b})
        lowest = std::min(lowest, (pose * end).z() - p.radius);
  }
  return std::round(-lowest * 1e4) / 1e4;
}

// Every link with geometry fitted (yaml.segments), bad elements (yaml.errors) and too large
// coarse primitives reported; the links without a segment noted in `yaml`. Returns the number of
// warnings.
// Fingers belong to the hand (a segment is a body between the arm's joints): their geometry at
// the zero posture, in the hand's frame, joins the hand's; they get no segment of their own.
void mergeFingers(const sca::KinematicModel& model, const std::vector<sca::Effector>& effectors,
                  std::vector<sca::LinkGeometry>& geometry, sca::RobotYaml& yaml)
{
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(state.q, state);
  auto find = [&](const std::string& link) {
    return std::find_if(geometry.begin(), geometry.end(), [&](const sca::LinkGeometry& g) { return g.link == link; });
  };
  for (const sca::Effector& e : effectors)
  {
    const int hand = model.linkIndex(e.frame);
    const auto hand_geometry = find(e.frame);
    if (hand_geometry == geometry.end())
      continue;
    const Eigen::Isometry3d to_hand = state.link_poses[static_cast<std::size_t>(hand)].inverse();
    for (int f : sca::fingerLinks(model, hand))
    {
      const auto finger = find(model.linkName(f));
      if (finger == geometry.end() || finger->shapes.empty())
        continue;
      for (sca::Shape shape : finger->shapes)
      {
        shape.pose = to_hand * state.link_poses[static_cast<std::size_t>(f)] * shape.pose;
        shape.source = finger->link + " " + shape.source;
        hand_geometry->shapes.push_back(shape);
      }
      yaml.merged_fingers.push_back(finger->link + " (into " + e.frame + ")");
      geometry.erase(finger);
    }
  }
}

int fitLinks(const Options& o, const Robot& robot, const std::vector<sca::Effector>& effectors, sca::RobotYaml& yaml)
{
  const std::string urdf_dir = directoryOf(o.urdf);
  std::vector<sca::LinkGeometry> geometry = sca::collectGeometry(
      *robot.urdf, robot.model.linkNames(), [&](const std::string& uri) { return loadMesh(uri, urdf_dir); },
      o.visual_fallback);
  mergeFingers(robot.model, effectors, geometry, yaml);
  const std::vector<int> trunk = sca::trunkChain(robot.model);
  int warnings = 0;
  for (const sca::LinkGeometry& g : geometry)
  {
    for (const std::string& e : g.errors)
    {
      const std::string consequence = g.shapes.empty() ? "; no segment" : "; element skipped";
      std::cerr << "fit_capsules: link '" << g.link << "': " << e << consequence << "\n";
      yaml.errors.push_back("link " + g.link + ": " + e + consequence);
    }
    if (g.shapes.empty())
    {
      if (g.ignored_visual)
        yaml.ignored_visual.push_back(g.link);
      else if (g.errors.empty())
        yaml.no_geometry.push_back(g.link);
      continue;
    }
    const int link = robot.model.linkIndex(g.link);
    const bool is_trunk = std::find(trunk.begin(), trunk.end(), link) != trunk.end();
    sca::LinkFitOptions fit_options;
    fit_options.max_fine = is_trunk ? o.max_fine_trunk : o.max_fine_limb;
    fit_options.fine_tolerance = o.fine_tolerance;
    fit_options.minimise_volume = o.minimise_volume;
    yaml.segments.push_back(sca::fitSegment(g, link, is_trunk, fit_options));
    const sca::LinkFit& fit = yaml.segments.back().fit;
    if (sca::coarseTooLarge(fit, o.warn_ratio))
    {
      ++warnings;
      std::cerr << "fit_capsules: warning: link '" << g.link << "': coarse primitive "
                << sca::fixedDecimals(fit.coarse_metrics.volumeRatio(), 1) << " x the geometry volume\n";
    }
  }
  return warnings;
}

// A link with mass but no geometry is worth a line of its own; massless ones are frames.
void reportLinksWithoutSegment(const urdf::ModelInterface& urdf, const sca::RobotYaml& yaml)
{
  std::string frames;
  for (const std::string& l : yaml.no_geometry)
  {
    const urdf::LinkConstSharedPtr link = urdf.getLink(l);
    if (link && link->inertial && link->inertial->mass > 0.0)
      std::cerr << "fit_capsules: link '" << l << "': no collision or visual geometry (it has mass); no segment\n";
    else
      frames += (frames.empty() ? "" : ", ") + l;
  }
  if (!frames.empty())
    std::cerr << "fit_capsules: links without geometry or mass (frames), no segment: " << frames << "\n";
  for (const std::string& l : yaml.ignored_visual)
    std::cerr << "fit_capsules: link '" << l << "': visual geometry only, not used (the URDF has collision "
              << "geometry elsewhere; --visual-fallback uses it); no segment\n";
}

// The robot YAML whose zones and component sections are copied.
struct GainTemplate
{
  std::string path;
  YAML::Node root;
  sca::Zones zones;
};

GainTemplate loadTemplate(const Options& o)
{
  GainTemplate t;
  t.path = o.template_yaml;
  if (t.path.empty())
  {
    const std::string package = ros::package::getPath("self_collision_avoidance");
    if (package.empty())
      throw std::runtime_error("package self_collision_avoidance not found (ROS_PACKAGE_PATH); give --template");
    t.path = package + "/config/humanoid.yaml";
  }
  t.root = sca::loadYamlFile(t.path);
  // The zones (paper Section V) are the template's, like the gains: the package keeps its
  // defaults in config/humanoid.yaml only.
  try
  {
    t.zones = sca::parseZones(sca::requireNode(t.root, "zones", ""), "zones");
  }
  catch (const sca::ConfigError& e)
  {
    throw std::runtime_error("template " + t.path + ": " + e.what());
  }
  return t;
}

// The checked pairs and exclusions, the separation search and the inseparable pairs reported.
sca::FittedPairs checkedPairs(const Options& o, const sca::KinematicModel& model,
                              const std::vector<sca::FittedSegment>& fitted, const sca::Zones& zones)
{
  std::vector<sca::Segment> segments;
  for (const sca::FittedSegment& s : fitted)
    segments.push_back(s.segment);
  const sca::FittedPairs pairs = sca::choosePairs(model, segments, zones, o.samples, o.seed);
  for (const sca::NeighbourPair& n : pairs.neighbours)
    std::cerr << "fit_capsules: pair " << sca::pairName(pairs.checked, n.pair) << " excluded, " << sca::neighbourText(n)
              << "\n";
  std::cerr << "fit_capsules: " << sca::searchSummary(pairs) << ": " << pairs.inseparable.size()
            << " pair(s) inseparable, excluded\n";
  for (const sca::PairSeparation& s : pairs.inseparable)
    std::cerr << "fit_capsules: pair " << sca::pairName(pairs.checked, s.pair) << " excluded, " << sca::separationText(s)
              << "\n";
  return pairs;
}

// The rest posture with the margin asked for; where pairs that can leave the yellow zone only
// by less than that block it, with half the margin, then with 1 mm (`margin` is the one found).
sca::RestPostureResult restPosture(const Options& o, const sca::KinematicModel& model, const sca::FittedPairs& pairs,
                                   const sca::Zones& zones, const std::vector<bool>& commanded, double& margin,
                                   int& warnings)
{
  sca::RestPostureOptions rest_options;
  rest_options.seed = o.seed;
  rest_options.movable = commanded;
  sca::RestPostureResult rest;
  for (const double m : {o.rest_margin, 0.5 * o.rest_margin, std::min(o.rest_margin, 0.001)})
  {
    margin = rest_options.margin = m;
    rest = sca::findRestPosture(model, pairs.checked, zones, rest_options);
    if (rest.clear)
      break;
  }
  if (rest.clear && margin < o.rest_margin)
    std::cerr << "fit_capsules: the rest posture is clear of the yellow zone by " << sca::fixedDecimals(margin, 4)
              << " m only, not by --rest-margin " << sca::fixedDecimals(o.rest_margin, 4) << " m\n";
  if (!rest.clear)
  {
    ++warnings;
    std::cerr << "fit_capsules: warning: no rest posture clear of the yellow zone found (" << rest.method
              << "); the closest pair " << rest.closest_pair << " is at " << sca::fixedDecimals(rest.min_distance, 4)
              << " m\n";
    for (const sca::RestBlocker& b : rest.blockers)
      std::cerr << "fit_capsules:   blocking: " << sca::restBlockerText(b) << "\n";
  }
  return rest;
}

// An arm that ends in a body, not in a frame (the leaf link, or a hand with its fingers, has
// geometry): the effector is the far end of that body, the end of its fine primitives' axes
// farthest from the link origin.
void effectorAtTheEnd(const sca::KinematicModel& model, const std::vector<sca::FittedSegment>& segments,
                      sca::Effector& e)
{
  const bool hand = !sca::fingerLinks(model, e.link_index).empty();  // its fingers are in its segment
  for (int l = 0; l < model.linkCount(); ++l)
    if (model.parentLink(l) == e.link_index && !hand)
      return;
  for (const sca::FittedSegment& s : segments)
  {
    if (s.segment.link_index != e.link_index)
      continue;
    Eigen::Vector3d far = Eigen::Vector3d::Zero();
    for (const sca::Primitive& p : s.segment.fine)
      for (const Eigen::Vector3d& end : {p.a, p.b})
        if (end.norm() > far.norm())
          far = end;
    if (far.norm() > 0.0)
    {
      e.point = far;
      e.has_point = true;
    }
  }
}

// The effectors named by side at `posture`, with the points given on the command line; the
// others at the end of their body once the segments are fitted (effectorAtTheEnd).
std::vector<sca::Effector> effectors(const Options& o, const sca::KinematicModel& model, const Eigen::VectorXd& rest)
{
  std::vector<std::string> links;
  std::vector<std::optional<Eigen::Vector3d>> points;
  for (const std::string& e : o.effectors)
  {
    links.emplace_back();
    points.push_back(effectorPoint(e, links.back()));
  }
  std::vector<sca::Effector> found =
      o.effectors.empty() ? sca::findArmEffectors(model, rest) : sca::namedEffectors(model, links, rest);
  if (found.empty())
    throw std::runtime_error("no arm effectors found (no link with three movable branches); give --effector LINK");
  for (sca::Effector& e : found)
  {
    const auto given = std::find(links.begin(), links.end(), e.frame);  // found is sorted left first
    const std::size_t k = static_cast<std::size_t>(given - links.begin());
    if (given != links.end() && points[k])
    {
      e.point = *points[k];
      e.has_point = true;
    }
  }
  return found;
}

// The template's component sections (yaml.gains), its DOF names mapped to this robot's
// (yaml.template_notes).
void templateGains(const Options& o, const GainTemplate& t, const sca::KinematicModel& model, sca::RobotYaml& yaml,
                   int& warnings)
{
  std::string template_urdf = o.template_urdf;
  if (template_urdf.empty())
  {
    std::string stem = t.path.substr(t.path.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    template_urdf = directoryOf(t.path) + "/../urdf/" + stem + ".urdf";
  }
  const sca::KinematicModel template_model = sca::modelFromUrdf(readFile(template_urdf), t.root);
  std::vector<int> segment_links;
  for (const sca::FittedSegment& s : yaml.segments)
    segment_links.push_back(s.segment.link_index);
  const sca::WalkingDofs walking = sca::findWalkingDofs(model, segment_links);
  // The template's walking DOFs are the ones its motion control names.
  const sca::WalkingDofs template_walking = sca::namedWalkingDofs(template_model, t.root);
  const sca::DofMapping mapping = sca::mapTemplateDofs(template_model, template_walking, model, walking);
  if (!walking.complete())
  {
    ++warnings;
    std::cerr << "fit_capsules: warning: no planar walking DOFs (prismatic x, y and revolute z at the root, moving the "
              << "whole robot) found; the motion control needs them (motion_control.walking.dofs)\n";
  }
  yaml.template_notes = mapping.notes;
  yaml.gains = sca::adaptGainSections(t.root, mapping, yaml.robot, yaml.template_notes);
}

// Loaded with the parsers the nodelets use: a config this tool writes must load as it is.
void checkLoads(const std::string& text, const Robot& robot_model, const Options& o)
{
  try
  {
    const YAML::Node root = YAML::Load(text);
    const sca::KinematicModel model = sca::modelFromUrdf(robot_model.text, root);
    const sca::RobotConfig robot = sca::parseRobotConfig(root, model);
    if (root["collision_avoidance"])
      sca::parseCollisionAvoidanceParams(root, model, robot);
    if (root["motion_control"])
      sca::MotionController(std::make_shared<const sca::KinematicModel>(model), robot,
                            sca::parseMotionControlConfig(root["motion_control"], model, "motion_control"));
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
}

void writeText(const std::string& text, const Options& o)
{
  if (o.out.empty())
  {
    std::cout << text;
    return;
  }
  std::ofstream out(o.out);
  if (!out)
    throw std::runtime_error(o.out + ": cannot write the file");
  out << text;
}

int run(const Options& o)
{
  const auto t0 = std::chrono::steady_clock::now();
  const Robot robot = loadRobot(o.urdf);
  sca::RobotYaml yaml;
  yaml.robot = robot.urdf->getName();
  yaml.urdf = packagePath(o.urdf);
  yaml.command_line = o.command_line;
  // Effectors first (named by side at the zero posture): their hands take in the fingers.
  yaml.effectors = effectors(o, robot.model, robot.model.makeState().q);
  yaml.effectors_given = !o.effectors.empty();
  int warnings = fitLinks(o, robot, yaml.effectors, yaml);
  if (o.effectors.empty())
    for (sca::Effector& e : yaml.effectors)
      effectorAtTheEnd(robot.model, yaml.segments, e);
  reportLinksWithoutSegment(*robot.urdf, yaml);
  if (yaml.segments.size() < 2)
    throw std::runtime_error("fewer than two links with usable geometry: nothing to check");
  const GainTemplate gain_template = loadTemplate(o);
  yaml.template_yaml = packagePath(gain_template.path);
  yaml.zones = gain_template.zones;
  yaml.warn_ratio = o.warn_ratio;
  yaml.pairs = checkedPairs(o, robot.model, yaml.segments, yaml.zones);
  // The DOFs the effectors need commanded, then a rest posture that moves only those.
  yaml.commanded = sca::commandedDofs(robot.model, yaml.effectors);
  yaml.rest = restPosture(o, robot.model, yaml.pairs, yaml.zones, yaml.commanded, yaml.rest_margin, warnings);
  yaml.dofs = robot.model.dofs();
  const int trunk = sca::findTrunkLink(robot.model);
  yaml.trunk = trunk < 0 ? std::string("?") : robot.model.linkName(trunk);
  templateGains(o, gain_template, robot.model, yaml, warnings);
  if (robot.model.planarBase())
  {
    yaml.floating_base = robot.model.planarBase();
    yaml.floating_base->height = standingHeight(robot.model, yaml.segments, yaml.rest.q);
  }
  const std::string text = sca::robotYamlText(yaml);
  checkLoads(text, robot, o);
  writeText(text, o);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "fit_capsules: " << yaml.segments.size() << " segments, " << yaml.pairs.checked.pairs.size()
            << " checked pairs, " << yaml.pairs.rigid.size() << " rigid, " << yaml.pairs.neighbours.size()
            << " neighbour and " << yaml.pairs.inseparable.size() << " inseparable pairs excluded, " << yaml.effectors.size() << " effectors; " << warnings
            << " warning(s); " << sca::fixedDecimals(seconds, 1) << " s"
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
