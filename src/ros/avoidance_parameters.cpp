#include <self_collision_avoidance/ros/avoidance_parameters.h>

#include <self_collision_avoidance/config_util.h>

#include <functional>

namespace self_collision_avoidance
{
namespace
{
using Params = CollisionAvoidanceParams;
using Config = CollisionAvoidanceConfig;

struct Row
{
  std::string name;
  bool reconfigurable;
  std::function<void(const ros::NodeHandle&, Params&)> read_private;
  std::function<void(const Params&, Config&)> to_config;
  std::function<void(const Config&, Params&)> from_config;
};

// A number or a flag: the same type in the parameters and the config. `config` null: start-up
// only.
template <class T>
Row value(const std::string& name, T Params::*param, T Config::*config)
{
  Row row{name, config != nullptr, [name, param](const ros::NodeHandle& pnh, Params& p) { pnh.getParam(name, p.*param); },
          nullptr, nullptr};
  if (config)
  {
    row.to_config = [param, config](const Params& p, Config& c) { c.*config = p.*param; };
    row.from_config = [param, config](const Config& c, Params& p) { p.*param = c.*config; };
  }
  return row;
}

// An enumeration, a string in the parameters and the config, parsed by the core.
template <class E>
Row choice(const std::string& name, E Params::*param, std::string Config::*config,
           bool (*parse)(const std::string&, E&), const char* (*name_of)(E), std::string (*choices)())
{
  auto parse_or_throw = [name, parse, choices](const std::string& where, const std::string& text, E& out) {
    if (!parse(text, out))
      throw ConfigError(where + ": must be " + choices() + ", got '" + text + "'");
  };
  return Row{name, true,
             [name, param, parse_or_throw](const ros::NodeHandle& pnh, Params& p) {
               std::string text;
               if (pnh.getParam(name, text))
                 parse_or_throw(pnh.resolveName(name), text, p.*param);
             },
             [param, config, name_of](const Params& p, Config& c) { c.*config = name_of(p.*param); },
             [name, param, config, parse_or_throw](const Config& c, Params& p) {
               parse_or_throw(name, c.*config, p.*param);
             }};
}

const std::vector<Row>& rows()
{
  static const std::vector<Row> table = {
      value("enabled", &Params::enabled, &Config::enabled),
      choice("pairs", &Params::pairs, &Config::pairs, parsePairSelection, pairSelectionName, pairSelectionChoices),
      value("spring_constant", &Params::spring_constant, &Config::spring_constant),
      value("compliance_scale", &Params::compliance_scale, &Config::compliance_scale),
      value("step_width", &Params::step_width, &Config::step_width),
      value("max_displacement", &Params::max_displacement, &Config::max_displacement),
      value("approach_distance", &Params::approach_distance, &Config::approach_distance),
      choice("approach_limit", &Params::approach_limit, &Config::approach_limit, parseApproachLimit,
             approachLimitName, approachLimitChoices),
      value("activation_band", &Params::activation_band, &Config::activation_band),
      value("joint_center_time_constant", &Params::joint_center_time_constant, &Config::joint_center_time_constant),
      value("interval_time_constant", &Params::interval_time_constant, &Config::interval_time_constant),
      value("recovery_tolerance", &Params::recovery_tolerance, &Config::recovery_tolerance),
      // Start-up only: the marker rate sizes no filter, and the stop is never reconfigured.
      value<double>("marker_rate", &Params::marker_rate, nullptr),
      value<bool>("red_zone_stop", &Params::red_zone_stop, nullptr),
  };
  return table;
}
}  // namespace

void readAvoidanceOverrides(const ros::NodeHandle& pnh, CollisionAvoidanceParams& params)
{
  for (const Row& row : rows())
    row.read_private(pnh, params);
}

void toReconfigureConfig(const CollisionAvoidanceParams& params, CollisionAvoidanceConfig& config)
{
  for (const Row& row : rows())
    if (row.reconfigurable)
      row.to_config(params, config);
}

void fromReconfigureConfig(const CollisionAvoidanceConfig& config, CollisionAvoidanceParams& params)
{
  for (const Row& row : rows())
    if (row.reconfigurable)
      row.from_config(config, params);
}

std::vector<std::string> avoidanceParameterNames(bool reconfigurable_only)
{
  std::vector<std::string> names;
  for (const Row& row : rows())
    if (row.reconfigurable || !reconfigurable_only)
      names.push_back(row.name);
  return names;
}

}  // namespace self_collision_avoidance
