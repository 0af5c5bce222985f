// JointState-style name/position arrays -> the joint vector q of a KinematicModel.
#include <self_collision_avoidance/joint_name_map.h>

#include <cmath>
#include <sstream>

namespace self_collision_avoidance
{
JointNameMap::JointNameMap(const KinematicModel& model) : JointNameMap(model, std::vector<bool>()) {}

JointNameMap::JointNameMap(const KinematicModel& model, const std::vector<bool>& subset)
  : model_dof_count_(model.dofCount())
{
  for (int i = 0; i < model.dofCount(); ++i)
  {
    if (!subset.empty() && !subset.at(static_cast<std::size_t>(i)))
      continue;
    const Dof& dof = model.dofs()[static_cast<std::size_t>(i)];
    dof_of_name_.emplace(dof.name, static_cast<int>(dof_names_.size()));
    dof_names_.push_back(dof.name);
    model_dof_.push_back(i);
    lower_.push_back(dof.lower);
    upper_.push_back(dof.upper);
  }
  source_of_dof_.assign(dof_names_.size(), -1);
}

bool JointNameMap::rebuild(const std::vector<std::string>& names, std::string& error)
{
  cache_valid_ = false;
  std::vector<int> source(dof_names_.size(), -1);
  for (std::size_t i = 0; i < names.size(); ++i)
  {
    const auto found = dof_of_name_.find(names[i]);
    if (found == dof_of_name_.end())
      continue;  // a joint the model does not have (e.g. a gripper): not ours
    if (source[found->second] >= 0)
    {
      error = "joint '" + names[i] + "' appears twice in the names";
      return false;
    }
    source[found->second] = static_cast<int>(i);
  }
  for (std::size_t dof = 0; dof < source.size(); ++dof)
  {
    if (source[dof] < 0)
    {
      error = "joint '" + dof_names_[dof] + "' is missing from the names";
      return false;
    }
  }
  source_of_dof_.swap(source);
  cached_names_ = names;
  cache_valid_ = true;
  return true;
}

bool JointNameMap::read(const std::vector<std::string>& names, const std::vector<double>& positions,
                        Eigen::VectorXd& q, std::string& error)
{
  if (names.size() != positions.size())
  {
    error = "got " + std::to_string(names.size()) + " joint names but " + std::to_string(positions.size()) +
            " positions";
    return false;
  }
  // Steady state: the same layout as last time (compared element by element, no allocation).
  if (!cache_valid_ || names != cached_names_)
  {
    if (!rebuild(names, error))
      return false;
  }
  for (std::size_t dof = 0; dof < source_of_dof_.size(); ++dof)
  {
    const double position = positions[static_cast<std::size_t>(source_of_dof_[dof])];
    if (!std::isfinite(position))
    {
      std::ostringstream out;
      out << "joint '" << dof_names_[dof] << "' has a non-finite position (" << position << ")";
      error = out.str();
      return false;
    }
    if (limit_tolerance_ >= 0.0 &&
        (position < lower_[dof] - limit_tolerance_ || position > upper_[dof] + limit_tolerance_))
    {
      std::ostringstream out;
      out << "joint '" << dof_names_[dof] << "' position " << position << " is outside its limits [" << lower_[dof]
          << ", " << upper_[dof] << "] by more than " << limit_tolerance_;
      error = out.str();
      return false;
    }
  }
  if (q.size() != model_dof_count_)
    q = Eigen::VectorXd::Zero(model_dof_count_);
  for (std::size_t dof = 0; dof < source_of_dof_.size(); ++dof)
    q[model_dof_[dof]] = positions[static_cast<std::size_t>(source_of_dof_[dof])];
  return true;
}

bool JointNameMap::read(const std::vector<std::string>& names, const std::vector<double>& positions, double stamp,
                        Eigen::VectorXd& q, std::string& error)
{
  if (stamp != 0.0 && last_stamp_ != 0.0 && !(stamp > last_stamp_))
  {
    std::ostringstream out;
    out.precision(12);
    out << "header.stamp " << stamp << (stamp == last_stamp_ ? " repeats" : " is before") << " the last accepted one ("
        << last_stamp_ << ")";
    error = out.str();
    return false;
  }
  if (!read(names, positions, q, error))
    return false;
  if (stamp != 0.0)
    last_stamp_ = stamp;
  return true;
}

void JointNameMap::setLimitTolerance(double tolerance) { limit_tolerance_ = tolerance; }

}  // namespace self_collision_avoidance
