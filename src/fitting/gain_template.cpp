// The template's component sections mapped to a fitted robot's DOFs (see gain_template.h).
#include <self_collision_avoidance/fitting/gain_template.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/fitting/capsule_fit.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace self_collision_avoidance
{
namespace
{
// A node on one line, for the notes: every collection of a copy set to flow style (a read node
// keeps its block style, which the emitter follows).
std::string flowText(const YAML::Node& node)
{
  YAML::Emitter out;
  YAML::Node copy = YAML::Clone(node);
  std::vector<YAML::Node> pending = {copy};
  while (!pending.empty())
  {
    YAML::Node n = pending.back();
    pending.pop_back();
    if (n.IsMap() || n.IsSequence())
      n.SetStyle(YAML::EmitterStyle::Flow);
    if (n.IsMap())
      for (const auto& entry : n)
        pending.push_back(entry.second);
    else if (n.IsSequence())
      for (const YAML::Node& item : n)
        pending.push_back(item);
  }
  out << copy;
  return out.c_str();
}

// A note on a dropped DOF, with the DOF it is about (the notes are listed by DOF).
struct DropNote
{
  std::string dof;
  std::string text;
};

// The mapping applied to one section (see adaptGainSections).
class SectionAdapter
{
public:
  SectionAdapter(const DofMapping& mapping, const std::string& robot) : mapping_(mapping), robot_(robot) {}

  YAML::Node adapted(const YAML::Node& in, const std::string& path)
  {
    if (in.IsMap())
      return adaptedMap(in, path);
    if (in.IsSequence())
      return adaptedSequence(in, path);
    YAML::Node out = YAML::Clone(in);
    if (in.IsScalar())
    {
      const auto renamed = mapping_.rename.find(in.Scalar());
      if (renamed != mapping_.rename.end())
        out = renamed->second;
    }
    return out;
  }

  std::vector<DropNote>& notes() { return notes_; }

private:
  bool dropped(const YAML::Node& n) const { return n.IsScalar() && mapping_.drop.count(n.Scalar()) > 0; }

  YAML::Node adaptedMap(const YAML::Node& in, const std::string& path)
  {
    YAML::Node out(YAML::NodeType::Map);
    out.SetStyle(in.Style());
    for (const auto& entry : in)
    {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : flowText(entry.first);
      const std::string entry_path = joinPath(path, key);
      if (dropped(entry.first))
      {
        notes_.push_back({key, "dropped '" + key + "' (not a DOF of " + robot_ + "): " + entry_path + ": " +
                                   flowText(entry.second)});
        continue;
      }
      out.force_insert(adapted(entry.first, entry_path), adapted(entry.second, entry_path));
    }
    return out;
  }

  YAML::Node adaptedSequence(const YAML::Node& in, const std::string& path)
  {
    YAML::Node out(YAML::NodeType::Sequence);
    out.SetStyle(in.Style());
    std::set<std::string> noted;
    for (const YAML::Node& item : in)
    {
      if (dropped(item))
      {
        if (noted.insert(item.Scalar()).second)
          notes_.push_back({item.Scalar(), "dropped '" + item.Scalar() + "' (not a DOF of " + robot_ +
                                               ") from: " + path + ": " + flowText(in)});
        continue;
      }
      out.push_back(adapted(item, path));
    }
    return out;
  }

  const DofMapping& mapping_;
  const std::string& robot_;
  std::vector<DropNote> notes_;
};
}  // namespace

WalkingDofs findWalkingDofs(const KinematicModel& model, const std::vector<int>& segment_links)
{
  WalkingDofs w;
  KinematicState state = model.makeState();
  model.forwardKinematics(state.q, state);
  for (const Joint& j : model.joints())  // parent before child: nearest the root first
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
    const JointType type = model.dofs()[j.dof].type;
    if (type == JointType::Prismatic && std::abs(axis.x()) > 0.999 && w.x < 0)
      w.x = j.dof;
    else if (type == JointType::Prismatic && std::abs(axis.y()) > 0.999 && w.y < 0)
      w.y = j.dof;
    else if (type != JointType::Prismatic && std::abs(axis.z()) > 0.999 && w.yaw < 0)
      w.yaw = j.dof;
  }
  return w;
}

WalkingDofs namedWalkingDofs(const KinematicModel& model, const YAML::Node& root)
{
  WalkingDofs w;
  const YAML::Node names = root["motion_control"]["walking"]["dofs"];
  if (names && names.IsMap())
  {
    auto dofOf = [&](const char* key) {
      return names[key] && names[key].IsScalar() ? model.dofIndex(names[key].Scalar()) : -1;
    };
    w.x = dofOf("x");
    w.y = dofOf("y");
    w.yaw = dofOf("yaw");
  }
  return w;
}

std::vector<std::string> dofRoles(const KinematicModel& model, const WalkingDofs& walking)
{
  std::vector<std::string> roles(model.dofCount());
  const int trunk = findTrunkLink(model);
  KinematicState state = model.makeState();
  model.forwardKinematics(state.q, state);
  for (std::size_t j = 0; j < model.joints().size(); ++j)
  {
    const Joint& joint = model.joints()[j];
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
        roles[d] = std::string("trunk ") + (model.dofs()[d].type == JointType::Prismatic ? "prismatic " : "revolute ") +
                   "xyz"[k];
    }
  }
  return roles;
}

DofMapping mapTemplateDofs(const KinematicModel& template_model, const WalkingDofs& template_walking,
                           const KinematicModel& model, const WalkingDofs& walking)
{
  const std::vector<std::string> roles = dofRoles(model, walking);
  const std::vector<std::string> template_roles = dofRoles(template_model, template_walking);
  DofMapping mapping;
  std::set<std::string> taken;  // DOFs of this robot already named by the template
  for (const Dof& d : template_model.dofs())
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
      mapping.rename[name] = model.dofs()[match].name;
      taken.insert(model.dofs()[match].name);
      mapping.notes.push_back("'" + name + "' -> '" + model.dofs()[match].name +
                              "' (the same role: " + template_roles[t] + ")");
    }
    else
      mapping.drop.insert(name);
  }
  return mapping;
}

bool isRobotSection(const std::string& name)
{
  static const std::set<std::string> kRobotSections = {"zones", "floating_base", "segments", "exclusions", "effectors", "rest_posture"};
  return kRobotSections.count(name) > 0;
}

std::vector<GainSection> adaptGainSections(const YAML::Node& template_root, const DofMapping& mapping,
                                           const std::string& robot, std::vector<std::string>& notes)
{
  std::vector<GainSection> sections;
  for (const auto& entry : template_root)
  {
    const std::string name = entry.first.Scalar();
    if (isRobotSection(name))
      continue;
    SectionAdapter adapter(mapping, robot);
    sections.push_back({name, adapter.adapted(entry.second, name)});
    // Per section, by DOF.
    std::vector<DropNote>& dropped = adapter.notes();
    std::stable_sort(dropped.begin(), dropped.end(),
                     [](const DropNote& a, const DropNote& b) { return a.dof < b.dof; });
    for (const DropNote& n : dropped)
      notes.push_back(n.text);
  }
  return sections;
}

void emitAsRead(YAML::Emitter& out, const YAML::Node& node)
{
  const std::string& tag = node.Tag();
  if (!tag.empty() && tag != "?" && tag != "!")
    out << YAML::VerbatimTag(tag);
  switch (node.Type())
  {
    case YAML::NodeType::Scalar:
      if (tag == "!")
        out << YAML::DoubleQuoted;
      out << node.Scalar();
      return;
    case YAML::NodeType::Sequence:
      out << (node.Style() == YAML::EmitterStyle::Flow ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const YAML::Node& item : node)
        emitAsRead(out, item);
      out << YAML::EndSeq;
      return;
    case YAML::NodeType::Map:
      out << (node.Style() == YAML::EmitterStyle::Flow ? YAML::Flow : YAML::Block) << YAML::BeginMap;
      for (const auto& entry : node)
      {
        out << YAML::Key;
        emitAsRead(out, entry.first);
        out << YAML::Value;
        emitAsRead(out, entry.second);
      }
      out << YAML::EndMap;
      return;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      out << YAML::Null;
      return;
  }
}

}  // namespace self_collision_avoidance
