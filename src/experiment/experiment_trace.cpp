#include <self_collision_avoidance/experiment/experiment_trace.h>

#include <self_collision_avoidance/zones.h>

#include <iomanip>
#include <stdexcept>

namespace self_collision_avoidance
{
ExperimentTrace::ExperimentTrace(const std::string& path, const KinematicModel& model) : model_(model), out_(path)
{
  if (!out_)
    throw std::runtime_error("cannot write the trace " + path);
  out_ << std::setprecision(10);
  out_ << "name,time_s,effector_x,effector_y,effector_z,error_m,commanded_x,commanded_y,commanded_z,"
          "displacement_x,displacement_y,displacement_z,min_distance_m,zone,link_a,link_b,avoidance_active,"
          "interval_active,base_x,base_y,base_yaw,dofs_at_limit,obstacle_distance_m\n";
}

void ExperimentTrace::write(const std::string& name, const TargetRunSample& s, const Eigen::Vector3d& target,
                            const AvoidanceOutput& a, int effector, const std::string& limits)
{
  const std::size_t e = static_cast<std::size_t>(effector);
  const Eigen::Vector3d& c = a.commanded_targets[e];
  const Eigen::Vector3d& d = a.intervals[e].displacement;
  out_ << name << ',' << s.time << ',' << s.effector.x() << ',' << s.effector.y() << ',' << s.effector.z() << ','
       << (target - s.effector).norm() << ',' << c.x() << ',' << c.y() << ',' << c.z() << ',' << d.x() << ','
       << d.y() << ',' << d.z() << ',' << s.min_distance << ',' << zoneName(s.zone) << ','
       << (a.link_a >= 0 ? model_.linkName(a.link_a) : "") << ','
       << (a.link_b >= 0 ? model_.linkName(a.link_b) : a.obstacle_b) << ',' << (s.avoidance_active ? 1 : 0) << ','
       << (s.interval_active ? 1 : 0) << ',' << s.base.x() << ',' << s.base.y() << ',' << s.base.z() << ','
       << limits << ',' << s.obstacle_distance << '\n';
}

}  // namespace self_collision_avoidance
