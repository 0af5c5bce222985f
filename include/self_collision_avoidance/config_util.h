/// @file
/// Helpers for reading the robot YAML (config/<robot>.yaml) with errors that name the entry.
/// Every loader in the core reports a bad entry as a ConfigError whose message starts with the
/// entry's path, e.g. "segments[3] (l_forearm).coarse.radius: must be > 0, got -0.01".
#pragma once

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
class ConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A number as the error messages of the core show it: up to 10 significant digits.
std::string formatNumber(double value);

/// "a.b" from ("a", "b"); "b" from ("", "b").
std::string joinPath(const std::string& path, const std::string& key);

/// The child `key` of `node`, which must be a map; throws "<path>.<key>: missing".
YAML::Node requireNode(const YAML::Node& node, const std::string& key, const std::string& path);

/// A finite number; throws naming the entry if missing or not a number.
double requireDouble(const YAML::Node& node, const std::string& key, const std::string& path);
/// As requireDouble, the number must be > 0.
double requirePositive(const YAML::Node& node, const std::string& key, const std::string& path);
/// As requireDouble, the number must be >= 0.
double requireNonNegative(const YAML::Node& node, const std::string& key, const std::string& path);
/// The number if present, else `fallback`; a present but bad value still throws.
double optionalDouble(const YAML::Node& node, const std::string& key, const std::string& path,
                      double fallback);
std::string requireString(const YAML::Node& node, const std::string& key, const std::string& path);
bool requireBool(const YAML::Node& node, const std::string& key, const std::string& path);
/// A sequence of three finite numbers.
Eigen::Vector3d requireVector3(const YAML::Node& node, const std::string& key,
                               const std::string& path);

/// The names of the keys of a map node, in file order.
std::vector<std::string> mapKeys(const YAML::Node& node, const std::string& path);
/// Refuses a key of the map `node` that is not in `known`: a misspelt key, or one an older
/// release had, would otherwise be ignored without a word. ConfigError "path.key: unknown key
/// (expected one of a, b, ...)".
void requireKnownKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& known);

/// A command-line value of the tools (src/tools): the whole of `text` a finite number in
/// [lo, hi]; else a ConfigError naming the option, e.g. "--rate: expected a number in [1, 1e+06],
/// got 'x'".
double parseNumberArgument(const std::string& option, const std::string& text, double lo, double hi);
/// As parseNumberArgument, the number must also be whole (a count, a seed): "1.5" is refused.
double parseWholeNumberArgument(const std::string& option, const std::string& text, double lo, double hi);
/// As parseNumberArgument, the number must be > 0 (no upper bound but finite).
double parsePositiveArgument(const std::string& option, const std::string& text);

/// A command-line tool's --help: true when an argument is -h or --help, after printing `help`
/// (the usage and what the tool does) to standard output; the tool then exits with status 0.
bool printHelpIfAsked(int argc, char** argv, const char* help);

/// The tolerances of a PeriodMonitor (latency_stats.h) read from configuration: a deadline is
/// missed after more than deadline_tolerance control periods (> 1), a stall after more than
/// stall_tolerance (> deadline_tolerance); else a ConfigError that names the entry as given.
void checkPeriodTolerances(double deadline_tolerance, const std::string& deadline_name, double stall_tolerance,
                           const std::string& stall_name);

}  // namespace self_collision_avoidance
