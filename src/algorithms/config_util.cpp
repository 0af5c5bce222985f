// Reading the robot YAML with errors that start with the path of the offending entry.
#include <self_collision_avoidance/config_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace self_collision_avoidance
{
namespace
{
// The path as shown at the start of a message; the document itself has the empty path.
std::string shown(const std::string& path) { return path.empty() ? std::string("(document root)") : path; }

[[noreturn]] void fail(const std::string& path, const std::string& what)
{
  throw ConfigError(shown(path) + ": " + what);
}

std::string describe(const YAML::Node& node)
{
  switch (node.Type())
  {
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "nothing";
  }
}

double scalarToDouble(const YAML::Node& node, const std::string& path)
{
  if (!node.IsScalar())
    fail(path, "must be a number, got " + describe(node));
  double value = 0.0;
  try
  {
    value = node.as<double>();
  }
  catch (const YAML::Exception&)
  {
    fail(path, "must be a number, got " + describe(node));
  }
  if (!std::isfinite(value))
    fail(path, "must be a finite number, got " + describe(node));
  return value;
}
}  // namespace

std::string formatNumber(double value)
{
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string joinPath(const std::string& path, const std::string& key)
{
  return path.empty() ? key : path + "." + key;
}

YAML::Node requireNode(const YAML::Node& node, const std::string& key, const std::string& path)
{
  if (!node.IsMap())
    fail(path, "must be a map, got " + describe(node));
  const YAML::Node child = node[key];
  // "key:" with no value is as good as missing.
  if (!child.IsDefined() || child.IsNull())
    fail(joinPath(path, key), "missing");
  return child;
}

double requireDouble(const YAML::Node& node, const std::string& key, const std::string& path)
{
  return scalarToDouble(requireNode(node, key, path), joinPath(path, key));
}

double requirePositive(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const double value = requireDouble(node, key, path);
  if (!(value > 0.0))
    fail(joinPath(path, key), "must be > 0, got " + formatNumber(value));
  return value;
}

double requireNonNegative(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const double value = requireDouble(node, key, path);
  if (!(value >= 0.0))
    fail(joinPath(path, key), "must be >= 0, got " + formatNumber(value));
  return value;
}

double optionalDouble(const YAML::Node& node, const std::string& key, const std::string& path,
                      double fallback)
{
  if (!node.IsMap())
    fail(path, "must be a map, got " + describe(node));
  const YAML::Node child = node[key];
  if (!child.IsDefined() || child.IsNull())
    return fallback;
  return scalarToDouble(child, joinPath(path, key));
}

std::string requireString(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const YAML::Node child = requireNode(node, key, path);
  if (!child.IsScalar())
    fail(joinPath(path, key), "must be a string, got " + describe(child));
  const std::string value = child.Scalar();
  if (value.empty())
    fail(joinPath(path, key), "must not be empty");
  return value;
}

bool requireBool(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const YAML::Node child = requireNode(node, key, path);
  if (child.IsScalar())
  {
    try
    {
      return child.as<bool>();
    }
    catch (const YAML::Exception&)
    {
    }
  }
  fail(joinPath(path, key), "must be true or false, got " + describe(child));
}

Eigen::Vector3d requireVector3(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const YAML::Node child = requireNode(node, key, path);
  const std::string child_path = joinPath(path, key);
  if (!child.IsSequence() || child.size() != 3)
    fail(child_path, "must be a list of three numbers [x, y, z], got " +
                         (child.IsSequence() ? "a list of " + std::to_string(child.size()) : describe(child)));
  Eigen::Vector3d value;
  for (std::size_t i = 0; i < 3; ++i)
    value[static_cast<Eigen::Index>(i)] = scalarToDouble(child[i], child_path + "[" + std::to_string(i) + "]");
  return value;
}

std::vector<std::string> mapKeys(const YAML::Node& node, const std::string& path)
{
  if (!node.IsMap())
    fail(path, "must be a map, got " + describe(node));
  std::vector<std::string> keys;
  for (const auto& entry : node)
  {
    if (!entry.first.IsScalar())
      fail(path, "keys must be names, got " + describe(entry.first));
    keys.push_back(entry.first.Scalar());
  }
  return keys;
}

void requireKnownKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& known)
{
  for (const std::string& key : mapKeys(node, path))
  {
    if (std::find(known.begin(), known.end(), key) != known.end())
      continue;
    std::string list;
    for (const std::string& name : known)
      list += (list.empty() ? "" : ", ") + name;
    fail(joinPath(path, key), "unknown key (expected one of " + list + ")");
  }
}

namespace
{
// The whole of `text` as a finite number, else a ConfigError "<option>: expected <what>, got '<text>'".
double parseFinite(const std::string& option, const std::string& text, const std::string& what)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value))
    throw ConfigError(option + ": expected " + what + ", got '" + text + "'");
  return value;
}
}  // namespace

double parseNumberArgument(const std::string& option, const std::string& text, double lo, double hi)
{
  const std::string what = "a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]";
  const double value = parseFinite(option, text, what);
  if (value < lo || value > hi)
    throw ConfigError(option + ": expected " + what + ", got '" + text + "'");
  return value;
}

double parseWholeNumberArgument(const std::string& option, const std::string& text, double lo, double hi)
{
  const double value = parseNumberArgument(option, text, lo, hi);
  if (value != std::floor(value))
    throw ConfigError(option + ": expected a whole number in [" + formatNumber(lo) + ", " + formatNumber(hi) +
                      "], got '" + text + "'");
  return value;
}

double parsePositiveArgument(const std::string& option, const std::string& text)
{
  const double value = parseFinite(option, text, "a number > 0");
  if (!(value > 0.0))
    throw ConfigError(option + ": expected a number > 0, got '" + text + "'");
  return value;
}

bool printHelpIfAsked(int argc, char** argv, const char* help)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help")
    {
      std::fputs(help, stdout);
      return true;
    }
  }
  return false;
}

void checkPeriodTolerances(double deadline_tolerance, const std::string& deadline_name, double stall_tolerance,
                           const std::string& stall_name)
{
  if (!(deadline_tolerance > 1.0) || !std::isfinite(deadline_tolerance))
    fail(deadline_name, "must be > 1 (control periods), got " + formatNumber(deadline_tolerance));
  if (!(stall_tolerance > deadline_tolerance))
    fail(stall_name, "must be > deadline_tolerance " + formatNumber(deadline_tolerance) + " (control periods), got " +
                         formatNumber(stall_tolerance));
}

}  // namespace self_collision_avoidance
