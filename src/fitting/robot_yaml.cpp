// The robot YAML of a fit, written with yaml-cpp's emitter (see robot_yaml.h).
#include <self_collision_avoidance/fitting/robot_yaml.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
constexpr int kDigits = 4;  // 0.1 mm
constexpr double kQuantum = 1e-4;

double roundTo(double v) { return std::round(v / kQuantum) * kQuantum; }

// The radius r rounded up to the quantum; "up" tolerates 1e-9 m, far below the 1e-6 m the tests
// allow, so that 0.07 + rounding noise stays 0.07.
double roundedUp(double r) { return std::ceil(r / kQuantum - 1e-5) * kQuantum; }

// A joint value for the file: rounded to 0.1 mrad (or 0.1 mm), inside the limits.
std::string jointValue(double q, const Dof& dof)
{
  double r = roundTo(q);
  if (r > dof.upper)
    r = std::floor(dof.upper / kQuantum) * kQuantum;
  if (r < dof.lower)
    r = std::ceil(dof.lower / kQuantum) * kQuantum;
  return fixedDecimals(r, kDigits);
}

std::string metricsComment(const FitMetrics& m)
{
  std::ostringstream s;
  if (std::isfinite(m.geometry_volume) && m.geometry_volume > 0.0)
    s << "volume " << fixedDecimals(m.volumeRatio(), 2) << " x geometry";
  else
    s << "volume " << fixedDecimals(m.primitive_volume * 1e3, 3) << " dm^3 (geometry volume unknown: open mesh)";
  if (m.volume_estimated)
    s << " (Monte Carlo)";
  s << ", max protrusion " << fixedDecimals(m.max_protrusion * 1e3, 1) << " mm";
  return s.str();
}

std::string shapeKinds(const LinkGeometry& g)
{
  static const char* const kNames[][2] = {
      {"sphere", "spheres"}, {"box", "boxes"}, {"cylinder", "cylinders"}, {"mesh", "meshes"}};
  int count[4] = {0, 0, 0, 0};
  for (const Shape& s : g.shapes)
    ++count[static_cast<int>(s.type)];
  std::string out;
  for (int k = 0; k < 4; ++k)
    if (count[k] > 0)
      out += (out.empty() ? "" : ", ") + std::to_string(count[k]) + " " + kNames[k][count[k] > 1 ? 1 : 0];
  return out;
}

// A blank line, then the comment (if any) of the next top-level section.
void startSection(YAML::Emitter& out, const std::string& comment)
{
  out << YAML::Newline << YAML::Newline;
  if (!comment.empty())
    out << YAML::Comment(comment);
}

void emitVector(YAML::Emitter& out, const Eigen::Vector3d& v)
{
  out << YAML::Flow << YAML::BeginSeq << fixedDecimals(v.x(), kDigits) << fixedDecimals(v.y(), kDigits)
      << fixedDecimals(v.z(), kDigits) << YAML::EndSeq;
}

void emitPrimitive(YAML::Emitter& out, const Primitive& p)
{
  out << YAML::Flow << YAML::BeginMap;
  if (p.is_sphere)
  {
    out << YAML::Key << "type" << YAML::Value << "sphere" << YAML::Key << "center" << YAML::Value;
    emitVector(out, p.a);
  }
  else
  {
    out << YAML::Key << "type" << YAML::Value << "capsule" << YAML::Key << "a" << YAML::Value;
    emitVector(out, p.a);
    out << YAML::Key << "b" << YAML::Value;
    emitVector(out, p.b);
  }
  out << YAML::Key << "radius" << YAML::Value << fixedDecimals(p.radius, kDigits) << YAML::EndMap;
}

std::string headerComment(const RobotYaml& c)
{
  std::ostringstream s;
  s << "Robot configuration of '" << c.robot << "', written by fit_capsules from " << c.urdf << ":\n  "
    << c.command_line << "\n"
    << "Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component\n"
    << "sections copied from " << c.template_yaml << ", which documents them.\n"
    << "Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are\n"
    << "rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from\n"
    << "the primitives' surface to the geometry (how far the model stands out of the real body).";
  for (const std::string& n : c.errors)
    s << "\nERROR " << n;
  if (!c.no_geometry.empty())
  {
    s << "\nNo geometry (no segment):";
    for (const std::string& l : c.no_geometry)
      s << " " << l;
  }
  if (!c.ignored_visual.empty())
  {
    s << "\nVisual geometry only, not used (the URDF has collision geometry elsewhere):";
    for (const std::string& l : c.ignored_visual)
      s << " " << l;
  }
  if (!c.merged_fingers.empty())
  {
    s << "\nFingers merged into their hand's segment (at the zero posture):";
    for (const std::string& l : c.merged_fingers)
      s << " " << l;
  }
  return s.str();
}

void emitZones(YAML::Emitter& out, const Zones& zones)
{
  out << YAML::Comment("Paper Section V (from the template).");
  out << YAML::Key << "zones" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "warning" << YAML::Value << fixedDecimals(zones.warning_zone);
  out << YAML::Key << "yellow" << YAML::Value << fixedDecimals(zones.yellow_zone);
  out << YAML::Key << "red" << YAML::Value << fixedDecimals(zones.red_zone);
  out << YAML::EndMap;
}

void emitSegment(YAML::Emitter& out, const FittedSegment& s, double warn_ratio)
{
  std::string coarse_comment = metricsComment(s.fit.coarse_metrics);
  if (coarseTooLarge(s.fit, warn_ratio))
    coarse_comment += "; WARNING: the coarse primitive is " + fixedDecimals(s.fit.coarse_metrics.volumeRatio(), 1) +
                      " x the geometry volume (> " + fixedDecimals(warn_ratio, 1) +
                      "): the coarse layer refines this link often; check its geometry";
  const std::size_t fine_count = s.fit.fine.size();
  const std::string fine_comment = std::to_string(fine_count) + (fine_count == 1 ? " primitive: " : " primitives: ") +
                                   metricsComment(s.fit.fine_metrics);
  out << YAML::BeginMap;
  out << YAML::Key << "link" << YAML::Value << s.segment.link << YAML::Comment(s.geometry);
  out << YAML::Key << "coarse" << YAML::Value;
  emitPrimitive(out, s.segment.coarse);
  out << YAML::Comment(coarse_comment);
  out << YAML::Key << "fine" << YAML::Value << YAML::Comment(fine_comment) << YAML::BeginSeq;
  for (const Primitive& f : s.segment.fine)
    emitPrimitive(out, f);
  out << YAML::EndSeq << YAML::EndMap;
}

// Words (or other units that must stay whole, e.g. pair names) joined by spaces into lines of at
// most `width` characters where they fit.
std::string wrapped(const std::vector<std::string>& units, std::size_t width)
{
  std::string out, line;
  for (const std::string& unit : units)
  {
    if (!line.empty() && line.size() + 1 + unit.size() > width)
    {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + unit;
  }
  return out + line;
}

std::vector<std::string> words(const std::string& text)
{
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

std::string exclusionsComment(const FittedPairs& pairs)
{
  const CapsuleModel& capsules = pairs.checked;
  std::ostringstream s;
  std::vector<std::string> adjacent =
      words("Adjacent (the tree path between them passes through no other segment; the loader excludes them anyway):");
  for (const SegmentPair& p : pairs.adjacent)
    adjacent.push_back(pairName(capsules, p));
  s << "Pairs never checked.\n" << wrapped(adjacent, 100);
  s << "\nListed below, each with the rule that excludes it:\n"
    << "- rigid: no DOF changes their relative pose (every joint between them is fixed): their distance\n"
    << "  is a constant of the design that the avoidance could not change;\n"
    << "- neighbours: every joint between them is in one joint group, revolute joints one after the\n"
    << "  other whose axes pass within " << fixedDecimals(pairs.group_tolerance * 1e3, 1)
    << " mm of one point (a 2- or 3-axis joint; links on fixed\n"
    << "  joints are one body): they meet at that joint by construction, like adjacent links, whichever\n"
    << "  parts of the joint carry geometry (the comment gives the nearest they come);\n"
    << "- inseparable: the largest distance of their fine models over the DOFs on the tree path between\n"
    << "  them is below the yellow zone (" << fixedDecimals(pairs.yellow_zone * 1e3, 1)
    << " mm): no motion takes them out of it (in contact throughout\n"
    << "  where it is 0 or less).\n"
    << wrapped(words(searchSummary(pairs) + "."), 100);
  return s.str();
}

void emitExclusions(YAML::Emitter& out, const FittedPairs& pairs)
{
  out << YAML::Key << "exclusions" << YAML::Value;
  if (pairs.rigid.empty() && pairs.neighbours.empty() && pairs.inseparable.empty())
  {
    out << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
    return;
  }
  out << YAML::BeginSeq;
  for (const NeighbourPair& n : pairs.neighbours)
    out << YAML::Flow << YAML::BeginSeq << pairs.checked.segments[n.pair.a].link
        << pairs.checked.segments[n.pair.b].link << YAML::EndSeq << YAML::Comment(neighbourText(n));
  for (const std::vector<PairSeparation>* list : {&pairs.rigid, &pairs.inseparable})
    for (const PairSeparation& s : *list)
      out << YAML::Flow << YAML::BeginSeq << pairs.checked.segments[s.pair.a].link
          << pairs.checked.segments[s.pair.b].link << YAML::EndSeq << YAML::Comment(separationText(s));
  out << YAML::EndSeq;
}

void emitEffectors(YAML::Emitter& out, const RobotYaml& c)
{
  out << YAML::Comment("Position tasks: " +
                       (c.effectors_given ? std::string("given with --effector.")
                                          : "the tips of the two longest chains from the trunk '" + c.trunk + "'."));
  out << YAML::Key << "effectors" << YAML::Value << YAML::BeginSeq;
  for (const Effector& e : c.effectors)
  {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << e.name << YAML::Key << "frame"
        << YAML::Value << e.frame;
    if (e.has_point)
    {
      out << YAML::Key << "point" << YAML::Value;
      emitVector(out, e.point);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emitFloatingBase(YAML::Emitter& out, const PlanarBase& b)
{
  startSection(out, "The URDF's root link has mass: its base floats. The paper's walking DOFs (Section IV) are a\n"
                    "virtual planar base from " + b.frame + " to the root, at the standing height (the lowest\n"
                    "segment point on z = 0 at the rest posture).");
  out << YAML::Key << "floating_base" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "frame" << YAML::Value << b.frame;
  out << YAML::Key << "joints" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value
      << b.x << YAML::Key << "y" << YAML::Value << b.y << YAML::Key << "yaw" << YAML::Value << b.yaw << YAML::EndMap;
  out << YAML::Key << "height" << YAML::Value << fixedDecimals(b.height, 4);
  out << YAML::EndMap;
}

// motion_control.commanded_joints when some DOFs are only measured (legs, fingers).
YAML::Node withCommandedJoints(const YAML::Node& section, const RobotYaml& c)
{
  if (std::all_of(c.commanded.begin(), c.commanded.end(), [](bool b) { return b; }))
    return section;
  YAML::Node copy = YAML::Clone(section);
  YAML::Node list(YAML::NodeType::Sequence);
  list.SetStyle(YAML::EmitterStyle::Flow);
  for (std::size_t i = 0; i < c.dofs.size() && i < c.commanded.size(); ++i)
    if (c.commanded[i])
      list.push_back(c.dofs[i].name);
  copy["commanded_joints"] = list;
  return copy;
}

void emitRestPosture(YAML::Emitter& out, const RobotYaml& c)
{
  std::string comment = "Rest posture (the joint center of eq. 4 outside the yellow zone): " + c.rest.method +
                        ".\nClosest checked pair there: " + c.rest.closest_pair + " at " +
                        fixedDecimals(c.rest.min_distance, 4) + " m" +
                        (c.rest.clear ? " (clear of the yellow zone + " + fixedDecimals(c.rest_margin, 3) + " m)"
                                      : " (NOT clear of the yellow zone + " + fixedDecimals(c.rest_margin, 3) + " m)") +
                        ".";
  for (const RestBlocker& b : c.rest.blockers)
  {
    std::string text = wrapped(words("Blocking: " + restBlockerText(b)), 98);
    for (std::size_t i = text.find('\n'); i != std::string::npos; i = text.find('\n', i + 1))
      text.insert(i + 1, "  ");
    comment += "\n" + text;
  }
  out << YAML::Comment(comment);
  out << YAML::Key << "rest_posture" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < c.dofs.size(); ++i)
    out << YAML::Key << c.dofs[i].name << YAML::Value << jointValue(c.rest.q[static_cast<int>(i)], c.dofs[i]);
  out << YAML::EndMap;
}

void emitGains(YAML::Emitter& out, const RobotYaml& c)
{
  if (!c.template_notes.empty())
  {
    std::string notes = "The sections below are copied from " + c.template_yaml + ", joint names mapped to this robot:";
    for (const std::string& n : c.template_notes)
      notes += "\n  " + n;
    startSection(out, notes);
  }
  for (const GainSection& section : c.gains)
  {
    startSection(out, "");
    out << YAML::Key << section.name << YAML::Value;
    emitAsRead(out, section.name == "motion_control" ? withCommandedJoints(section.value, c) : section.value);
  }
}
}  // namespace

std::string fixedDecimals(double v, int digits)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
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

Primitive roundedOutwards(const Primitive& p)
{
  // The end points move by at most e, so the radius grows by e and is then rounded up.
  Primitive r = p;
  r.a = p.a.unaryExpr(&roundTo);
  r.b = p.is_sphere ? r.a : Eigen::Vector3d(p.b.unaryExpr(&roundTo));
  const double moved = std::max((r.a - p.a).norm(), (r.b - p.b).norm());
  r.radius = roundedUp(p.radius + moved);
  r.is_sphere = p.is_sphere || r.a == r.b;
  if (r.is_sphere)
    r.b = r.a;
  return r;
}

Primitive grownToContain(Primitive outer, const Primitive& inner)
{
  // A capsule contains another when it contains the balls at its ends.
  for (const Eigen::Vector3d& c : {inner.a, inner.b})
  {
    const double excess = primitiveSignedDistance(outer, c) + inner.radius;
    if (excess > 0.0)
      outer.radius = roundedUp(outer.radius + excess);
  }
  return outer;
}

FittedSegment fitSegment(const LinkGeometry& geometry, int link_index, bool trunk_link, const LinkFitOptions& options)
{
  FittedSegment out;
  out.fit = fitLink(geometry.shapes, options);
  Segment& s = out.segment;
  s.link = geometry.link;
  s.link_index = link_index;
  s.fine.clear();
  for (const Primitive& f : out.fit.fine)
    s.fine.push_back(roundedOutwards(f));
  s.coarse = roundedOutwards(out.fit.coarse);
  for (const Primitive& f : s.fine)
    s.coarse = grownToContain(s.coarse, f);
  out.geometry =
      std::string(geometry.from_visual ? "visual" : "collision") + ": " + shapeKinds(geometry) +
      (geometry.errors.empty() ? "" : " (" + std::to_string(geometry.errors.size()) + " element(s) unreadable)") +
      (trunk_link ? "; trunk link" : "");
  return out;
}

std::string pairName(const CapsuleModel& c, const SegmentPair& p)
{
  return "[" + c.segments[p.a].link + ", " + c.segments[p.b].link + "]";
}

std::string separationText(const PairSeparation& s)
{
  std::string names;
  for (const std::string& n : s.dof_names)
    names += (names.empty() ? "" : ", ") + n;
  const std::string mm = fixedDecimals(std::abs(s.max_distance) * 1e3, 1);
  if (s.dofs.empty())
    return "rigid: " + (s.max_distance > 0.0 ? mm + " mm apart" : "overlapping by " + mm + " mm") +
           " in every posture (no DOF between them)";
  const std::string over = "over its " + std::to_string(s.dofs.size()) + " path DOF" + (s.dofs.size() == 1 ? "" : "s") +
                           " (" + names + ")" + (s.sampled ? ", random points" : "");
  if (s.max_distance <= 0.0)
    return "inseparable, always in contact: overlapping by at least " + mm + " mm " + over;
  return "inseparable: at most " + mm + " mm apart " + over;
}

std::string neighbourText(const NeighbourPair& n)
{
  std::string names;
  for (const std::string& j : n.joints)
    names += (names.empty() ? "" : ", ") + j;
  return "neighbours: one joint group between them (" + names + "; axes within " +
         fixedDecimals(n.spread * 1e3, 1) + " mm of one point; nearest " + fixedDecimals(n.min_distance * 1e3, 1) +
         " mm)";
}

std::string searchSummary(const FittedPairs& pairs)
{
  const SeparationOptions& o = pairs.search;
  return "Separation search of " + std::to_string(pairs.searched) + " pairs: a grid over the limits of up to " +
         std::to_string(o.max_grid_dofs) + " path DOFs, " + std::to_string(o.samples) + " random samples (seed " +
         std::to_string(o.seed) + ") of the path DOFs of the " + std::to_string(pairs.sampled) +
         " pairs with more, each refined by a coordinate ascent";
}

std::string restBlockerText(const RestBlocker& b)
{
  return b.name + " at " + fixedDecimals(b.distance * 1e3, 1) + " mm: " + b.advice;
}

bool coarseTooLarge(const LinkFit& fit, double warn_ratio)
{
  const double ratio = fit.coarse_metrics.volumeRatio();
  return std::isfinite(ratio) && ratio > warn_ratio;
}

std::string robotYamlText(const RobotYaml& c)
{
  YAML::Emitter out;
  // The header comment ends its line itself: one newline makes the blank line.
  out << YAML::Comment(headerComment(c)) << YAML::BeginMap << YAML::Newline;
  emitZones(out, c.zones);
  if (c.floating_base)
    emitFloatingBase(out, *c.floating_base);
  startSection(out, "");
  out << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (const FittedSegment& s : c.segments)
    emitSegment(out, s, c.warn_ratio);
  out << YAML::EndSeq;
  startSection(out, exclusionsComment(c.pairs));
  emitExclusions(out, c.pairs);
  startSection(out, "");
  emitEffectors(out, c);
  startSection(out, "");
  emitRestPosture(out, c);
  emitGains(out, c);
  out << YAML::EndMap;
  if (!out.good())
    throw std::runtime_error("writing the robot YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace self_collision_avoidance
