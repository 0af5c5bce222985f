// The robot part of config/<robot>.yaml: zones, capsule model (paper Section II), pairs,
// effectors and rest posture. Every refusal names the entry (see config_util.h).
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace self_collision_avoidance
{
namespace
{
// Numbers as written in YAML: a fine primitive may touch its coarse one to this, m.
constexpr double kContainmentTolerance = 1e-9;

// How far (m) the farthest end ball of `inner` reaches outside `outer`; <= 0: contained.
double containmentExcess(const Primitive& outer, const Primitive& inner)
{
  double excess = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& end : { inner.a, inner.b })
    excess = std::max(excess, closestPointsSegmentSegment(end, end, outer.a, outer.b).distance + inner.radius -
                                  outer.radius);
  return excess;
}
}  // namespace

namespace
{
std::string indexed(const std::string& path, std::size_t index)
{
  return path + "[" + std::to_string(index) + "]";
}

Primitive parsePrimitive(const YAML::Node& node, const std::string& path)
{
  if (!node.IsMap())
    throw ConfigError(path + ": must be a map {type: capsule|sphere, ...}");
  const std::string type = requireString(node, "type", path);
  Primitive primitive;
  if (type == "capsule")
  {
    requireKnownKeys(node, path, {"type", "a", "b", "radius"});
    primitive.a = requireVector3(node, "a", path);
    primitive.b = requireVector3(node, "b", path);
    primitive.radius = requirePositive(node, "radius", path);
    // A capsule of zero length is a sphere; storing it as one spares every consumer the
    // undefined axis direction.
    primitive.is_sphere = primitive.a == primitive.b;
  }
  else if (type == "sphere")
  {
    requireKnownKeys(node, path, {"type", "center", "radius"});
    primitive.is_sphere = true;
    primitive.a = requireVector3(node, "center", path);
    primitive.b = primitive.a;
    primitive.radius = requirePositive(node, "radius", path);
  }
  else
  {
    throw ConfigError(joinPath(path, "type") + ": unknown primitive type '" + type +
                      "' (expected capsule or sphere)");
  }
  return primitive;
}

std::vector<Segment> parseSegments(const YAML::Node& root, const KinematicModel& model)
{
  if (!root["segments"])
    throw ConfigError("segments: missing: the robot YAML has no capsule model (the self distance needs one; for a "
                      "URDF with mesh collision geometry fit it: rosrun self_collision_avoidance fit_capsules)");
  const YAML::Node segments_node = requireNode(root, "segments", "");
  if (!segments_node.IsSequence())
    throw ConfigError("segments: must be a list of segments");
  std::vector<Segment> segments;
  for (std::size_t i = 0; i < segments_node.size(); ++i)
  {
    const YAML::Node entry = segments_node[i];
    const std::string index_path = indexed("segments", i);
    if (!entry.IsMap())
      throw ConfigError(index_path + ": must be a map {link, coarse, fine}");
    Segment segment;
    segment.link = requireString(entry, "link", index_path);
    segment.link_index = model.linkIndex(segment.link);
    if (segment.link_index < 0)
      throw ConfigError(index_path + ".link: unknown link '" + segment.link + "'");
    // From here on the path names the link too, so that the entry can be found by eye.
    const std::string path = index_path + " (" + segment.link + ")";
    for (std::size_t k = 0; k < segments.size(); ++k)
      if (segments[k].link == segment.link)
        throw ConfigError(path + ".link: duplicate segment: link '" + segment.link + "' already has " +
                          indexed("segments", k));
    requireKnownKeys(entry, path, {"link", "coarse", "fine"});
    segment.coarse = parsePrimitive(requireNode(entry, "coarse", path), joinPath(path, "coarse"));

    const YAML::Node fine = entry["fine"];
    const std::string fine_path = joinPath(path, "fine");
    if (fine.IsDefined() && !fine.IsNull())
    {
      if (!fine.IsSequence())
        throw ConfigError(fine_path + ": must be a list of primitives");
      if (fine.size() > static_cast<std::size_t>(kMaxFinePrimitives))
        throw ConfigError(fine_path + ": at most " + std::to_string(kMaxFinePrimitives) +
                          " primitives, got " + std::to_string(fine.size()));
      for (std::size_t k = 0; k < fine.size(); ++k)
        segment.fine.push_back(parsePrimitive(fine[k], indexed(fine_path, k)));
    }
    // The two-layer switch at the warning zone is safe only if the coarse distance is a lower
    // bound of the fine one (Section II), i.e. the coarse primitive contains each fine one: a
    // primitive is the hull of its end balls, so each end ball of a fine one must lie inside.
    for (std::size_t k = 0; k < segment.fine.size(); ++k)
    {
      const double outside = containmentExcess(segment.coarse, segment.fine[k]);
      if (outside > kContainmentTolerance)
        throw ConfigError(indexed(fine_path, k) + ": sticks out of the coarse primitive by " + formatNumber(outside) +
                          " m: the coarse primitive must contain every fine one (else a pair could reach the "
                          "red zone while the coarse layer still says it is outside the warning zone); grow "
                          "the coarse radius or length (fit_capsules writes models that hold this)");
    }
    // Without a fine model the coarse primitive is the fine model (Section II: the fine layer
    // refines a pair only where a finer model exists).
    if (segment.fine.empty())
      segment.fine.push_back(segment.coarse);
    segments.push_back(segment);
  }
  return segments;
}

// Two segments are adjacent when the tree path between their links passes through no other link
// that has a segment: they touch by construction (a joint between them).
bool adjacent(const KinematicModel& model, const CapsuleModel& capsules, const Segment& a, const Segment& b)
{
  for (int link : model.linksBetween(a.link_index, b.link_index))
    if (capsules.segmentIndex(model.linkName(link)) >= 0)
      return false;
  return true;
}

void parsePairs(const YAML::Node& root, const KinematicModel& model, CapsuleModel& capsules)
{
  const int n = static_cast<int>(capsules.segments.size());
  std::vector<std::vector<bool>> listed(n, std::vector<bool>(n, false));
  const YAML::Node exclusions = root["exclusions"];
  if (exclusions.IsDefined() && !exclusions.IsNull())
  {
    if (!exclusions.IsSequence())
      throw ConfigError("exclusions: must be a list of link pairs [a, b]");
    for (std::size_t i = 0; i < exclusions.size(); ++i)
    {
      const std::string path = indexed("exclusions", i);
      const YAML::Node pair = exclusions[i];
      if (!pair.IsSequence() || pair.size() != 2 || !pair[0].IsScalar() || !pair[1].IsScalar())
        throw ConfigError(path + ": must be a pair of link names [a, b]");
      int segment[2];
      for (std::size_t k = 0; k < 2; ++k)
      {
        const std::string link = pair[k].Scalar();
        if (model.linkIndex(link) < 0)
          throw ConfigError(path + ": unknown link '" + link + "'");
        segment[k] = capsules.segmentIndex(link);
        // Excluding a link without a segment excludes nothing: certainly not what was meant.
        if (segment[k] < 0)
          throw ConfigError(path + ": link '" + link + "' has no segment");
      }
      if (segment[0] == segment[1])
        throw ConfigError(path + ": a pair needs two different links, got '" + pair[0].Scalar() + "' twice");
      listed[segment[0]][segment[1]] = listed[segment[1]][segment[0]] = true;
    }
  }

  for (int a = 0; a < n; ++a)
  {
    for (int b = a + 1; b < n; ++b)
    {
      const SegmentPair pair{a, b};
      if (listed[a][b] || adjacent(model, capsules, capsules.segments[a], capsules.segments[b]))
        capsules.excluded.push_back(pair);
      else
        capsules.pairs.push_back(pair);
    }
  }
}

bool validEffectorName(const std::string& name)
{
  // The name becomes a topic namespace (<name>/target): a ROS graph name without slashes.
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])))
    return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::vector<Effector> parseEffectors(const YAML::Node& root, const KinematicModel& model)
{
  const YAML::Node node = requireNode(root, "effectors", "");
  if (!node.IsSequence())
    throw ConfigError("effectors: must be a list of {name, frame}");
  std::vector<Effector> effectors;
  for (std::size_t i = 0; i < node.size(); ++i)
  {
    const std::string index_path = indexed("effectors", i);
    const YAML::Node entry = node[i];
    if (!entry.IsMap())
      throw ConfigError(index_path + ": must be a map {name, frame}");
    Effector effector;
    effector.name = requireString(entry, "name", index_path);
    const std::string path = index_path + " (" + effector.name + ")";
    if (!validEffectorName(effector.name))
      throw ConfigError(path + ".name: must be a letter followed by letters, digits or '_' (it names topics)");
    requireKnownKeys(entry, path, {"name", "frame", "point"});
    effector.frame = requireString(entry, "frame", path);
    if (model.linkIndex(effector.frame) < 0)
      throw ConfigError(path + ".frame: unknown link '" + effector.frame + "'");
    effector.link_index = model.linkIndex(effector.frame);
    if (entry["point"].IsDefined())
    {
      effector.point = requireVector3(entry, "point", path);
      effector.has_point = true;
      effector.link_index = model.linkIndex(effector.name + "_point");
      if (effector.link_index < 0)
        throw ConfigError(path + ".point: the model has no point frame '" + effector.name +
                          "_point' (build it with modelFromUrdf)");
    }
    for (std::size_t k = 0; k < effectors.size(); ++k)
    {
      if (effectors[k].name == effector.name)
        throw ConfigError(path + ".name: duplicate effector: " + indexed("effectors", k) + " has the same name");
      if (effectors[k].frame == effector.frame && effectors[k].point == effector.point)
        throw ConfigError(path + ".frame: duplicate effector: " + indexed("effectors", k) + " (" +
                          effectors[k].name + ") has the same frame '" + effector.frame + "'");
    }
    effectors.push_back(effector);
  }
  return effectors;
}

Eigen::VectorXd parseRestPosture(const YAML::Node& root, const KinematicModel& model)
{
  Eigen::VectorXd rest(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
    rest[i] = std::min(std::max(0.0, model.dofs()[i].lower), model.dofs()[i].upper);
  const YAML::Node node = root["rest_posture"];
  if (!node.IsDefined() || node.IsNull())
    return rest;
  for (const std::string& name : mapKeys(node, "rest_posture"))
  {
    const std::string path = joinPath("rest_posture", name);
    const int dof = model.dofIndex(name);
    if (dof < 0)
    {
      const bool is_joint = std::any_of(model.joints().begin(), model.joints().end(),
                                        [&](const Joint& joint) { return joint.name == name; });
      if (is_joint)
        throw ConfigError(path + ": not an independent DOF (a fixed or mimic joint)");
      throw ConfigError(path + ": unknown joint");
    }
    const double value = requireDouble(node, name, "rest_posture");
    const Dof& limits = model.dofs()[dof];
    if (value < limits.lower || value > limits.upper)
      throw ConfigError(path + ": " + formatNumber(value) + " is outside the joint limits [" +
                        formatNumber(limits.lower) + ", " + formatNumber(limits.upper) + "]");
    rest[dof] = value;
  }
  return rest;
}
}  // namespace

int CapsuleModel::segmentIndex(const std::string& link) const
{
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (segments[i].link == link)
      return static_cast<int>(i);
  return -1;
}

void validateZones(const Zones& zones, const std::string& path)
{
  const bool finite = std::isfinite(zones.red_zone) && std::isfinite(zones.yellow_zone) &&
                      std::isfinite(zones.warning_zone);
  if (!finite || !(0.0 < zones.red_zone && zones.red_zone < zones.yellow_zone &&
                   zones.yellow_zone <= zones.warning_zone))
    throw ConfigError((path.empty() ? std::string("zones") : path) +
                      ": need 0 < red < yellow <= warning, got red " + formatNumber(zones.red_zone) +
                      " yellow " + formatNumber(zones.yellow_zone) + " warning " +
                      formatNumber(zones.warning_zone));
}

Zones parseZones(const YAML::Node& zones_node, const std::string& path)
{
  if (!zones_node.IsMap())
    throw ConfigError(path + ": must be a map {warning, yellow, red}");
  requireKnownKeys(zones_node, path, {"warning", "yellow", "red"});
  Zones zones;
  zones.warning_zone = requireDouble(zones_node, "warning", path);
  zones.yellow_zone = requireDouble(zones_node, "yellow", path);
  zones.red_zone = requireDouble(zones_node, "red", path);
  validateZones(zones, path);
  return zones;
}

namespace
{
PlanarBase parsePlanarBase(const YAML::Node& node)
{
  const std::string path = "floating_base";
  if (!node.IsMap())
    throw ConfigError(path + ": must be a map {frame, joints, height}");
  requireKnownKeys(node, path, {"frame", "joints", "height", "range", "max_speed", "max_yaw_rate"});
  PlanarBase base;
  base.frame = requireString(node, "frame", path);
  const YAML::Node joints = requireNode(node, "joints", path);
  const std::string joints_path = joinPath(path, "joints");
  requireKnownKeys(joints, joints_path, {"x", "y", "yaw"});
  base.x = requireString(joints, "x", joints_path);
  base.y = requireString(joints, "y", joints_path);
  base.yaw = requireString(joints, "yaw", joints_path);
  if (base.x == base.y || base.x == base.yaw || base.y == base.yaw)
    throw ConfigError(joints_path + ": x, y and yaw need three different names");
  base.height = requireDouble(node, "height", path);
  base.range = node["range"].IsDefined() ? requirePositive(node, "range", path) : base.range;
  base.max_speed = node["max_speed"].IsDefined() ? requirePositive(node, "max_speed", path) : base.max_speed;
  base.max_yaw_rate =
      node["max_yaw_rate"].IsDefined() ? requirePositive(node, "max_yaw_rate", path) : base.max_yaw_rate;
  return base;
}
}  // namespace

ModelExtensions parseModelExtensions(const YAML::Node& root)
{
  ModelExtensions extensions;
  if (!root.IsMap())
    return extensions;
  const YAML::Node base = root["floating_base"];
  if (base.IsDefined() && !base.IsNull())
    extensions.planar_base = parsePlanarBase(base);
  const YAML::Node effectors = root["effectors"];
  if (effectors.IsSequence())
    for (std::size_t i = 0; i < effectors.size(); ++i)
    {
      const YAML::Node entry = effectors[i];
      if (!entry.IsMap() || !entry["point"].IsDefined())
        continue;
      const std::string path = indexed("effectors", i);
      PointFrame frame;
      frame.name = requireString(entry, "name", path) + "_point";
      frame.parent = requireString(entry, "frame", path);
      frame.point = requireVector3(entry, "point", path);
      extensions.point_frames.push_back(frame);
    }
  return extensions;
}

KinematicModel modelFromUrdf(const std::string& urdf_xml, const YAML::Node& root)
{
  return KinematicModel::fromUrdfString(urdf_xml, parseModelExtensions(root));
}

RobotConfig parseRobotConfig(const YAML::Node& root, const KinematicModel& model)
{
  if (!root.IsMap())
    throw ConfigError("robot config: the YAML document must be a map (zones, segments, ...)");
  RobotConfig config;
  config.zones = parseZones(requireNode(root, "zones", ""), "zones");
  config.capsules.segments = parseSegments(root, model);
  parsePairs(root, model, config.capsules);
  config.effectors = parseEffectors(root, model);
  config.rest_posture = parseRestPosture(root, model);
  config.input_checks = parseInputChecks(root["input_checks"], "input_checks");
  return config;
}

YAML::Node loadYamlFile(const std::string& path)
{
  try
  {
    return YAML::LoadFile(path);
  }
  catch (const YAML::BadFile&)
  {
    throw ConfigError(path + ": cannot read the file");
  }
  catch (const YAML::ParserException& e)
  {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

}  // namespace self_collision_avoidance
