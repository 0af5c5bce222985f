// The fit_capsules tool as a user runs it (the built executable, next to this test binary):
// - biped7 (urdf/biped7.urdf, meshes only): the written config loads with every parser the
//   nodelets use, and every fitted primitive contains its link's mesh (read here with an
//   independent STL/OBJ reader, the URDF scale applied: every vertex and random surface points
//   inside within 1e-6 m); the shipped config/biped7.yaml is what the tool writes (all sections);
// - bad inputs (a missing mesh file, an unsupported format, a corrupt file, a link without
//   geometry): one clear message per link, the rest still fitted and loadable; COLLADA in
//   millimetres and OBJ through package://, file:// and the unit handling;
// - the command line: usage errors, unknown files and links.
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>

#include <gtest/gtest.h>
#include <ros/package.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using Eigen::Vector3d;

namespace
{
constexpr double kContainTolerance = 1e-6;

std::string sourcePath(const std::string& relative) { return std::string(SCA_SOURCE_DIR) + "/" + relative; }

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tempDir()
{
  static std::string dir;
  if (dir.empty())
  {
    char pattern[] = "/tmp/fit_capsules_test_XXXXXX";
    const char* made = mkdtemp(pattern);
    dir = made ? made : "/tmp";
  }
  return dir;
}

struct ToolRun
{
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs the built tool (in the same devel directory as this test binary).
ToolRun runTool(const std::string& args)
{
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string(".");
  dir = dir.substr(0, dir.find_last_of('/'));
  const std::string out = tempDir() + "/stdout", err = tempDir() + "/stderr";
  const std::string command = "cd " + std::string(SCA_SOURCE_DIR) + " && " + dir + "/fit_capsules " + args + " > " +
                              out + " 2> " + err;
  const int raw = std::system(command.c_str());
  ToolRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = readFile(out);
  run.err = readFile(err);
  return run;
}

// ---------------------------------------------------------------------------------------------
// Independent mesh readers (binary STL, OBJ with triangles).
struct Mesh
{
  std::vector<Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

Mesh readBinaryStl(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char header[80];
  in.read(header, 80);
  std::uint32_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 4);
  Mesh m;
  for (std::uint32_t i = 0; i < count && in; ++i)
  {
    float data[12];
    in.read(reinterpret_cast<char*>(data), sizeof data);
    char attribute[2];
    in.read(attribute, 2);
    const int base = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 3; ++k)
      m.vertices.emplace_back(data[3 + 3 * k], data[4 + 3 * k], data[5 + 3 * k]);
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

Mesh readObj(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  Mesh m;
  while (std::getline(in, line))
  {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v")
    {
      double x, y, z;
      s >> x >> y >> z;
      m.vertices.emplace_back(x, y, z);
    }
    else if (tag == "f")
    {
      std::array<int, 3> t;
      for (int k = 0; k < 3; ++k)
      {
        std::string index;
        s >> index;
        t[k] = std::stoi(index.substr(0, index.find('/'))) - 1;
      }
      m.triangles.push_back(t);
    }
  }
  return m;
}

std::string resolve(const std::string& uri)
{
  const std::string package = "package://";
  if (uri.rfind(package, 0) == 0)
  {
    const std::string rest = uri.substr(package.size());
    return ros::package::getPath(rest.substr(0, rest.find('/'))) + rest.substr(rest.find('/'));
  }
  if (uri.rfind("file://", 0) == 0)
    return uri.substr(7);
  return uri;
}

// Vertices and random surface points of a link's collision meshes, in the link frame.
std::vector<Vector3d> meshPoints(const urdf::Link& link, std::mt19937& rng)
{
  std::vector<Vector3d> points;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const urdf::CollisionSharedPtr& c : link.collision_array)
  {
    if (!c->geometry || c->geometry->type != urdf::Geometry::MESH)
      continue;
    const auto mesh = std::static_pointer_cast<urdf::Mesh>(c->geometry);
    const std::string path = resolve(mesh->filename);
    const Mesh m = path.size() > 4 && path.substr(path.size() - 4) == ".obj" ? readObj(path) : readBinaryStl(path);
    EXPECT_FALSE(m.triangles.empty()) << path;
    const Vector3d scale(mesh->scale.x, mesh->scale.y, mesh->scale.z);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Vector3d(c->origin.position.x, c->origin.position.y, c->origin.position.z);
    pose.linear() = Eigen::Quaterniond(c->origin.rotation.w, c->origin.rotation.x, c->origin.rotation.y,
                                       c->origin.rotation.z).toRotationMatrix();
    for (const Vector3d& v : m.vertices)
      points.push_back(pose * v.cwiseProduct(scale));
    for (const auto& t : m.triangles)
      for (int k = 0; k < 10; ++k)
      {
        double a = u(rng), b = u(rng);
        if (a + b > 1.0)
        {
          a = 1.0 - a;
          b = 1.0 - b;
        }
        const Vector3d& p0 = m.vertices[t[0]];
        const Vector3d x = p0 + a * (m.vertices[t[1]] - p0) + b * (m.vertices[t[2]] - p0);
        points.push_back(pose * x.cwiseProduct(scale));
      }
  }
  return points;
}

double unionDistance(const std::vector<sca::Primitive>& ps, const Vector3d& x)
{
  double d = std::numeric_limits<double>::infinity();
  for (const sca::Primitive& p : ps)
    d = std::min(d, sca::closestPointsSegmentSegment(p.a, p.b, x, x).distance - p.radius);
  return d;
}

double worstOutside(const std::vector<sca::Primitive>& ps, const std::vector<Vector3d>& points)
{
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vector3d& x : points)
    worst = std::max(worst, unionDistance(ps, x));
  return worst;
}

// Loads a written config with every parser the nodelets use; fails the test with the message.
sca::RobotConfig loadConfig(const std::string& text, const sca::KinematicModel& model)
{
  const YAML::Node root = YAML::Load(text);
  const sca::RobotConfig robot = sca::parseRobotConfig(root, model);
  sca::parseCollisionAvoidanceParams(root, model, robot);
  sca::parseMotionControlConfig(root["motion_control"], model, "motion_control");
  sca::parseKinematicSimConfig(root["simulation"], "simulation");
  return robot;
}

const sca::Segment* findSegment(const sca::RobotConfig& c, const std::string& link)
{
  for (const sca::Segment& s : c.capsules.segments)
    if (s.link == link)
      return &s;
  return nullptr;
}

std::string emit(const YAML::Node& n)
{
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

// The <link name="..."> ... </link> block of a URDF text, edited by `edit`.
std::string editLink(std::string urdf, const std::string& link, const std::function<std::string(std::string)>& edit)
{
  const std::size_t begin = urdf.find("<link name=\"" + link + "\">");
  const std::size_t end = urdf.find("</link>", begin);
  if (begin == std::string::npos || end == std::string::npos)
    throw std::runtime_error("no link " + link);
  return urdf.substr(0, begin) + edit(urdf.substr(begin, end - begin)) + urdf.substr(end);
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to)
{
  for (std::size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}
}  // namespace

// =============================================================================================

TEST(FitCapsules, Biped7IsFittedLoadsAndEveryPrimitiveContainsItsMesh)
{
  const std::string out = tempDir() + "/biped7.yaml";
  const ToolRun run = runTool("urdf/biped7.urdf --out " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string urdf_text = readFile(sourcePath("urdf/biped7.urdf"));
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf_text);
  // The robot has 21 DOF, with two 7-DOF arms.
  EXPECT_EQ(model.dofCount(), 21);
  for (const char* palm : {"LeftPalm", "RightPalm"})
  {
    int arm_dofs = 0;
    for (int d = 0; d < model.dofCount(); ++d)
      if (model.dofMovesLink(d, model.linkIndex(palm)) && !model.dofMovesLink(d, model.linkIndex("Torso")))
        ++arm_dofs;
    EXPECT_EQ(arm_dofs, 7) << palm;
  }
  sca::RobotConfig config;
  try
  {
    config = loadConfig(readFile(out), model);
  }
  catch (const std::exception& e)
  {
    FAIL() << "the written config does not load: " << e.what();
  }
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_text);
  ASSERT_TRUE(urdf);
  int meshed_links = 0;
  std::mt19937 rng(29);
  for (const auto& entry : urdf->links_)
  {
    const urdf::Link& link = *entry.second;
    if (link.collision_array.empty())
      continue;
    ++meshed_links;
    const sca::Segment* s = findSegment(config, link.name);
    ASSERT_NE(s, nullptr) << link.name << " has a mesh but no segment";
    const std::vector<Vector3d> points = meshPoints(link, rng);
    ASSERT_GT(points.size(), 100u) << link.name;
    EXPECT_LE(worstOutside({s->coarse}, points), kContainTolerance) << link.name << " coarse";
    EXPECT_LE(worstOutside(s->fine, points), kContainTolerance) << link.name << " fine";
    // Coarse contains fine: the balls at the ends of every fine primitive.
    for (const sca::Primitive& f : s->fine)
      for (const Vector3d& c : {f.a, f.b})
        EXPECT_LE(sca::closestPointsSegmentSegment(s->coarse.a, s->coarse.b, c, c).distance + f.radius,
                  s->coarse.radius + kContainTolerance)
            << link.name;
    // Not absurdly loose: the coarse primitive's radius is below the largest extent of the mesh.
    double extent = 0.0;
    for (const Vector3d& p : points)
      for (const Vector3d& q : {points.front(), points.back()})
        extent = std::max(extent, (p - q).norm());
    EXPECT_LT(s->coarse.radius, extent) << link.name;
  }
  EXPECT_EQ(meshed_links, 15);
  EXPECT_EQ(static_cast<int>(config.capsules.segments.size()), meshed_links);
  ASSERT_EQ(config.effectors.size(), 2u);
  EXPECT_EQ(config.effectors[0].name, "left_arm");
  EXPECT_EQ(config.effectors[0].frame, "LeftPalm");
  EXPECT_EQ(config.effectors[1].name, "right_arm");
  EXPECT_EQ(config.effectors[1].frame, "RightPalm");
  // The walking DOFs of the template were mapped to this robot's.
  const YAML::Node root = YAML::LoadFile(out);
  EXPECT_EQ(root["motion_control"]["walking"]["dofs"]["x"].as<std::string>(), "WalkX");
  EXPECT_EQ(root["motion_control"]["walking"]["dofs"]["yaw"].as<std::string>(), "WalkYaw");
  // Reported on stderr: the separation search with the count and seed of its random samples.
  EXPECT_NE(run.err.find("Separation search of 70 pairs"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("2000 random samples (seed 1)"), std::string::npos) << run.err;
  // Every listed exclusion says which rule excludes it, with its figure (the legs are rigid; the
  // torso is across the 2-axis waist from the pelvis' body, legs included).
  const std::string text = readFile(out);
  const auto count = [&](const std::string& rule) {
    std::size_t n = 0;
    for (std::size_t i = text.find("]  # " + rule); i != std::string::npos; i = text.find("]  # " + rule, i + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("rigid: "), 15u) << text;
  EXPECT_EQ(count("neighbours: "), 6u) << text;
  EXPECT_EQ(count("rigid: ") + count("neighbours: ") + count("inseparable"), root["exclusions"].size()) << text;
}

// Every section, the gains copied from config/humanoid.yaml included: after a change there (or
// to the fitter, or to the URDF) the fitted file must be written again.
void expectFittedFileIsWhatTheToolWrites(const std::string& urdf, const std::string& options, const std::string& yaml)
{
  const ToolRun run = runTool(urdf + " " + options);
  ASSERT_EQ(run.status, 0) << run.err;
  const YAML::Node fresh = YAML::Load(run.out);
  const YAML::Node shipped = YAML::LoadFile(sourcePath(yaml));
  std::set<std::string> keys;
  for (const YAML::Node& root : {fresh, shipped})
    for (const auto& entry : root)
      keys.insert(entry.first.as<std::string>());
  for (const std::string& key : keys)
    EXPECT_EQ(emit(fresh[key]), emit(shipped[key])) << key << ": " << yaml << " is stale; regenerate it with "
                                                    << "rosrun self_collision_avoidance fit_capsules " << urdf << " "
                                                    << options << (options.empty() ? "" : " ") << "--out " << yaml;
}

TEST(FitCapsules, TheShippedBiped7ConfigIsWhatTheToolWrites)
{
  expectFittedFileIsWhatTheToolWrites("urdf/biped7.urdf", "", "config/biped7.yaml");
}

TEST(FitCapsules, TheH1AndG1FixtureConfigsAreWhatTheToolWrites)
{
  expectFittedFileIsWhatTheToolWrites("test/data/h1/h1.urdf", "", "test/data/h1/h1.yaml");
  expectFittedFileIsWhatTheToolWrites("test/data/g1/g1_29dof_rev_1_0.urdf", "--visual-fallback", "test/data/g1/g1.yaml");
}

// A real humanoid URDF as users bring them: the H1's root floats, its legs have 5 DOFs each (more
// than its 4-DOF arms), and its arms end at the elbow link.
TEST(FitCapsules, TheH1GetsAPlanarBaseArmEffectorsAndMeasuredLegs)
{
  const ToolRun run = runTool("test/data/h1/h1.urdf");
  ASSERT_EQ(run.status, 0) << run.err;
  const YAML::Node root = YAML::Load(run.out);
  ASSERT_TRUE(root["floating_base"]) << run.out;
  EXPECT_EQ(root["floating_base"]["frame"].as<std::string>(), "odom");
  EXPECT_GT(root["floating_base"]["height"].as<double>(), 0.9);  // the pelvis about 1 m up
  ASSERT_EQ(root["effectors"].size(), 2u);
  EXPECT_EQ(root["effectors"][0]["frame"].as<std::string>(), "left_elbow_link");
  EXPECT_EQ(root["effectors"][1]["frame"].as<std::string>(), "right_elbow_link");
  EXPECT_TRUE(root["effectors"][0]["point"]) << "the arm ends in a body: the effector is its far end";
  std::set<std::string> commanded;
  for (const YAML::Node& n : root["motion_control"]["commanded_joints"])
    commanded.insert(n.as<std::string>());
  EXPECT_TRUE(commanded.count("walk_x") && commanded.count("torso_joint") && commanded.count("left_elbow_joint"));
  EXPECT_FALSE(commanded.count("left_knee_joint") || commanded.count("right_hip_yaw_joint"));
  EXPECT_EQ(root["motion_control"]["walking"]["dofs"]["x"].as<std::string>(), "walk_x");
  EXPECT_NE(run.out.find("(clear of the yellow zone"), std::string::npos) << "no clear rest posture";

  // The point given on the command line.
  const ToolRun given = runTool("test/data/h1/h1.urdf --effector left_elbow_link:0.2,0,-0.01 right_elbow_link");
  ASSERT_EQ(given.status, 0) << given.err;
  const YAML::Node g = YAML::Load(given.out);
  EXPECT_DOUBLE_EQ(g["effectors"][0]["point"][0].as<double>(), 0.2);
  EXPECT_DOUBLE_EQ(g["effectors"][0]["point"][2].as<double>(), -0.01);
  EXPECT_FALSE(g["effectors"][1]["point"]) << "a link given without a point is its origin";
  const ToolRun bad = runTool("test/data/h1/h1.urdf --effector left_elbow_link:0.2,0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("expected LINK:X,Y,Z"), std::string::npos) << bad.err;
}

TEST(FitCapsules, BadInputsGetOneMessagePerLinkAndTheRestIsFitted)
{
  const std::string meshes = "package://self_collision_avoidance/urdf/meshes/biped7/";
  const std::string data = "package://self_collision_avoidance/test/data/";
  std::string urdf = readFile(sourcePath("urdf/biped7.urdf"));
  // A missing mesh file.
  urdf = editLink(urdf, "LeftHand", [&](std::string b) { return replaceAll(b, "hand.stl", "missing_hand.stl"); });
  // An unsupported format (a valid PLY file).
  urdf = editLink(urdf, "RightHand", [&](std::string b) { return replaceAll(b, meshes + "hand.stl", data + "fit_part.ply"); });
  // A corrupt file in a link that has a second, good element.
  urdf = editLink(urdf, "Head", [&](std::string b) {
    b = replaceAll(b, meshes + "head.obj", data + "fit_corrupt.stl");
    return b + "<collision><origin xyz=\"0 0 0.1\"/><geometry><sphere radius=\"0.1\"/></geometry></collision>\n";
  });
  // A link without any geometry.
  urdf = editLink(urdf, "LeftFoot", [&](std::string b) {
    b.erase(b.find("<visual>"), b.find("</collision>") + std::string("</collision>").size() - b.find("<visual>"));
    return b;
  });
  // COLLADA authored in millimetres (package://), OBJ by an absolute file:// URI.
  urdf = editLink(urdf, "LeftForearm", [&](std::string b) { return replaceAll(b, meshes + "forearm.stl", data + "fit_box_mm.dae"); });
  urdf = editLink(urdf, "RightForearm",
                  [&](std::string b) { return replaceAll(b, meshes + "forearm.stl", "file://" + sourcePath("test/data/fit_box.obj")); });
  const std::string path = tempDir() + "/bad.urdf";
  std::ofstream(path) << urdf;
  const std::string out = tempDir() + "/bad.yaml";
  const ToolRun run = runTool(path + " --out " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  auto reported = [&](const std::string& link, const std::string& what) {
    std::istringstream lines(run.err);
    std::string line;
    while (std::getline(lines, line))
      if (line.find("link '" + link + "'") != std::string::npos && line.find(what) != std::string::npos)
        return true;
    return false;
  };
  EXPECT_TRUE(reported("LeftHand", "missing_hand.stl")) << run.err;
  EXPECT_TRUE(reported("LeftHand", "cannot open")) << run.err;
  EXPECT_TRUE(reported("RightHand", "unsupported mesh format '.ply'")) << run.err;
  EXPECT_TRUE(reported("Head", "fit_corrupt.stl")) << run.err;
  EXPECT_TRUE(reported("Head", "element skipped")) << run.err;
  EXPECT_TRUE(reported("LeftFoot", "no collision or visual geometry")) << run.err;
  // The messages are in the file too.
  const std::string text = readFile(out);
  EXPECT_NE(text.find("missing_hand.stl"), std::string::npos);
  EXPECT_NE(text.find("unsupported mesh format"), std::string::npos);

  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf);
  sca::RobotConfig config;
  try
  {
    config = loadConfig(text, model);
  }
  catch (const std::exception& e)
  {
    FAIL() << "the written config does not load: " << e.what();
  }
  EXPECT_EQ(findSegment(config, "LeftHand"), nullptr);
  EXPECT_EQ(findSegment(config, "RightHand"), nullptr);
  EXPECT_EQ(findSegment(config, "LeftFoot"), nullptr);
  EXPECT_EQ(config.capsules.segments.size(), 12u);
  // The head keeps its good element: the sphere.
  const sca::Segment* head = findSegment(config, "Head");
  ASSERT_NE(head, nullptr);
  EXPECT_TRUE(head->coarse.is_sphere);
  EXPECT_NEAR(head->coarse.radius, 0.1, 1e-4);
  // COLLADA in millimetres: 0.04 x 0.04 x 0.2 m, z from 0 to -0.2 (read as metres it would be
  // 1000 times larger).
  const sca::Segment* dae = findSegment(config, "LeftForearm");
  ASSERT_NE(dae, nullptr);
  std::vector<Vector3d> corners;
  for (double x : {-0.02, 0.02})
    for (double y : {-0.02, 0.02})
      for (double z : {0.0, -0.2})
        corners.emplace_back(x, y, z);
  EXPECT_LE(worstOutside({dae->coarse}, corners), kContainTolerance);
  EXPECT_LE(worstOutside(dae->fine, corners), kContainTolerance);
  EXPECT_LT(dae->coarse.radius, 0.03);
  EXPECT_GT(dae->coarse.radius, 0.028);  // the half diagonal of the 0.04 m square cross-section
  // OBJ by file://: 0.03 x 0.05 x 0.2 m.
  const sca::Segment* obj = findSegment(config, "RightForearm");
  ASSERT_NE(obj, nullptr);
  corners.clear();
  for (double x : {-0.015, 0.015})
    for (double y : {-0.025, 0.025})
      for (double z : {0.0, -0.2})
        corners.emplace_back(x, y, z);
  EXPECT_LE(worstOutside({obj->coarse}, corners), kContainTolerance);
  EXPECT_LE(worstOutside(obj->fine, corners), kContainTolerance);
  EXPECT_LT(obj->coarse.radius, 0.04);
}

TEST(FitCapsules, CommandLine)
{
  ToolRun run = runTool("");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("no URDF given"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("usage: fit_capsules URDF"), std::string::npos) << run.err;

  run = runTool("urdf/biped7.urdf --no-such-option");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("unknown option --no-such-option"), std::string::npos) << run.err;

  run = runTool("urdf/no_such_robot.urdf");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("urdf/no_such_robot.urdf: cannot read the file"), std::string::npos) << run.err;

  run = runTool("urdf/biped7.urdf --effector NoSuchLink");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("--effector NoSuchLink: no such link"), std::string::npos) << run.err;

  // Effectors given: named by their side.
  run = runTool("urdf/biped7.urdf --effector LeftHand --effector RightHand");
  ASSERT_EQ(run.status, 0) << run.err;
  const YAML::Node root = YAML::Load(run.out);
  ASSERT_EQ(root["effectors"].size(), 2u);
  EXPECT_EQ(root["effectors"][0]["frame"].as<std::string>(), "LeftHand");
  EXPECT_EQ(root["effectors"][0]["name"].as<std::string>(), "left_arm");
  EXPECT_EQ(root["effectors"][1]["frame"].as<std::string>(), "RightHand");
}

TEST(FitCapsules, TheHumanoidFitLoadsWithTheHandWrittenEffectorsAndSegments)
{
  const ToolRun run = runTool("urdf/humanoid.urdf");
  ASSERT_EQ(run.status, 0) << run.err;
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfFile(sourcePath("urdf/humanoid.urdf"));
  const sca::RobotConfig hand = sca::parseRobotConfig(sca::loadYamlFile(sourcePath("config/humanoid.yaml")), model);
  sca::RobotConfig fitted;
  try
  {
    fitted = loadConfig(run.out, model);
  }
  catch (const std::exception& e)
  {
    FAIL() << "the written config does not load: " << e.what();
  }
  ASSERT_EQ(fitted.effectors.size(), hand.effectors.size());
  for (std::size_t i = 0; i < hand.effectors.size(); ++i)
    EXPECT_EQ(fitted.effectors[i].frame, hand.effectors[i].frame);
  EXPECT_EQ(fitted.capsules.segments.size(), hand.capsules.segments.size());
  for (const sca::Segment& s : hand.capsules.segments)
    EXPECT_NE(findSegment(fitted, s.link), nullptr) << s.link;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
