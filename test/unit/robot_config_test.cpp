// The robot-config loader (zones, capsule model, pairs, effectors, rest posture): the good test
// config and the shipped humanoid load as specified, and every bad entry is refused with a
// message that starts with the entry's path.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/robot_config.h>

#include <urdf_parser/urdf_parser.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>

using namespace self_collision_avoidance;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace
{
const std::string kSourceDir = SCA_SOURCE_DIR;
const std::string kTestUrdf = kSourceDir + "/test/data/test_robot.urdf";
const std::string kTestYaml = kSourceDir + "/test/data/test_robot.yaml";

class RobotConfigTest : public ::testing::Test
{
protected:
  RobotConfigTest() : model_(KinematicModel::fromUrdfFile(kTestUrdf)), good_(loadYamlFile(kTestYaml)) {}

  // A deep copy of the good config to break one entry of.
  YAML::Node copy() const { return YAML::Clone(good_); }

  // The message of the ConfigError that parsing `root` must throw.
  std::string refusal(const YAML::Node& root) const
  {
    try
    {
      parseRobotConfig(root, model_);
    }
    catch (const ConfigError& e)
    {
      return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << YAML::Dump(root);
    return "";
  }

  YAML::Node capsule(double radius) const
  {
    YAML::Node primitive;
    primitive["type"] = "capsule";
    primitive["a"] = std::vector<double>{0, 0, 0};
    primitive["b"] = std::vector<double>{0, 0, 0.1};
    primitive["radius"] = radius;
    return primitive;
  }

  KinematicModel model_;
  YAML::Node good_;
};

bool samePrimitive(const Primitive& x, const Primitive& y)
{
  return x.is_sphere == y.is_sphere && x.a == y.a && x.b == y.b && x.radius == y.radius;
}

std::set<std::pair<std::string, std::string>> namedPairs(const CapsuleModel& capsules,
                                                         const std::vector<SegmentPair>& pairs)
{
  std::set<std::pair<std::string, std::string>> named;
  for (const SegmentPair& pair : pairs)
  {
    std::string a = capsules.segments[pair.a].link;
    std::string b = capsules.segments[pair.b].link;
    if (b < a)
      std::swap(a, b);
    named.emplace(a, b);
  }
  return named;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// What a good config gives

TEST_F(RobotConfigTest, GoodConfigLoads)
{
  const RobotConfig config = parseRobotConfig(good_, model_);
  EXPECT_DOUBLE_EQ(config.zones.warning_zone, 0.1);
  EXPECT_DOUBLE_EQ(config.zones.yellow_zone, 0.05);
  EXPECT_DOUBLE_EQ(config.zones.red_zone, 0.003);

  const CapsuleModel& capsules = config.capsules;
  ASSERT_EQ(capsules.segments.size(), 8u);
  for (const Segment& segment : capsules.segments)
  {
    EXPECT_EQ(segment.link_index, model_.linkIndex(segment.link)) << segment.link;
    EXPECT_FALSE(segment.fine.empty()) << segment.link;
    EXPECT_GT(segment.coarse.radius, 0.0);
  }
  EXPECT_EQ(capsules.segmentIndex("forearm"), 3);
  EXPECT_EQ(capsules.segmentIndex("tool"), -1);

  // No fine model (absent or empty): the coarse primitive is the fine model.
  for (const char* link : {"column", "upper_arm", "hand"})
  {
    const Segment& segment = capsules.segments[capsules.segmentIndex(link)];
    ASSERT_EQ(segment.fine.size(), 1u) << link;
    EXPECT_TRUE(samePrimitive(segment.fine[0], segment.coarse)) << link;
  }
  const Segment& body = capsules.segments[capsules.segmentIndex("body")];
  ASSERT_EQ(body.fine.size(), 2u);
  EXPECT_FALSE(body.fine[0].is_sphere);
  EXPECT_EQ(body.fine[0].b, Eigen::Vector3d(0, 0, 0.2));
  EXPECT_DOUBLE_EQ(body.fine[0].radius, 0.12);
  EXPECT_TRUE(body.fine[1].is_sphere);
  EXPECT_EQ(body.fine[1].a, Eigen::Vector3d(0, 0, 0.3));
  EXPECT_EQ(body.fine[1].b, body.fine[1].a);
  // A capsule of zero length is stored as a sphere.
  const Segment& forearm = capsules.segments[capsules.segmentIndex("forearm")];
  ASSERT_EQ(forearm.fine.size(), 3u);
  EXPECT_TRUE(forearm.fine[2].is_sphere);
  EXPECT_FALSE(forearm.fine[1].is_sphere);
  const Segment& hand = capsules.segments[capsules.segmentIndex("hand")];
  EXPECT_TRUE(hand.coarse.is_sphere);
  EXPECT_EQ(hand.coarse.a, Eigen::Vector3d(0, 0, -0.05));

  ASSERT_EQ(config.effectors.size(), 2u);
  EXPECT_EQ(config.effectors[0].name, "arm");
  EXPECT_EQ(config.effectors[0].frame, "tool");
  EXPECT_EQ(config.effectors[0].link_index, model_.linkIndex("tool"));
  EXPECT_EQ(config.effectors[1].link_index, model_.linkIndex("head"));

  // Named DOFs as given, the rest 0 clamped into the limits.
  ASSERT_EQ(config.rest_posture.size(), model_.dofCount());
  EXPECT_DOUBLE_EQ(config.rest_posture[model_.dofIndex("shoulder")], 0.3);
  EXPECT_DOUBLE_EQ(config.rest_posture[model_.dofIndex("elbow")], -0.5);
  EXPECT_DOUBLE_EQ(config.rest_posture[model_.dofIndex("lift")], 0.25);
  for (int i = 0; i < model_.dofCount(); ++i)
  {
    const std::string& name = model_.dofs()[i].name;
    if (name != "shoulder" && name != "elbow" && name != "lift")
    {
      EXPECT_DOUBLE_EQ(config.rest_posture[i], std::min(std::max(0.0, model_.dofs()[i].lower), model_.dofs()[i].upper))
          << name;
    }
  }
}

TEST_F(RobotConfigTest, PairsAreAllPairsMinusExclusionsMinusAdjacent)
{
  const RobotConfig config = parseRobotConfig(good_, model_);
  const CapsuleModel& capsules = config.capsules;
  const int n = static_cast<int>(capsules.segments.size());
  // Every i < j pair is either checked or excluded, never both.
  std::set<std::pair<int, int>> seen;
  for (const auto* list : {&capsules.pairs, &capsules.excluded})
    for (const SegmentPair& pair : *list)
    {
      EXPECT_LT(pair.a, pair.b);
      EXPECT_TRUE(seen.emplace(pair.a, pair.b).second) << pair.a << "," << pair.b << " twice";
    }
  EXPECT_EQ(static_cast<int>(seen.size()), n * (n - 1) / 2);

  // Worked out by hand from test_robot.urdf (see the comment at the top of test_robot.yaml).
  const std::set<std::pair<std::string, std::string>> expected_excluded = {
      {"body", "column"},     {"carriage", "column"}, {"body", "upper_arm"},    {"body", "head"},
      {"forearm", "upper_arm"}, {"forearm", "hand"},    {"finger_tip", "hand"},
      {"body", "forearm"},    {"hand", "head"},  // listed
  };
  EXPECT_EQ(namedPairs(capsules, capsules.excluded), expected_excluded);
  EXPECT_EQ(capsules.pairs.size(), 19u);
}

TEST_F(RobotConfigTest, ExclusionsWorkInEitherOrder)
{
  YAML::Node root = copy();
  root["exclusions"][0][0] = "forearm";
  root["exclusions"][0][1] = "body";
  const RobotConfig config = parseRobotConfig(root, model_);
  EXPECT_EQ(namedPairs(config.capsules, config.capsules.excluded).count({"body", "forearm"}), 1u);
  EXPECT_EQ(config.capsules.pairs.size(), 19u);
}

TEST_F(RobotConfigTest, WithoutExclusionsOnlyAdjacentPairsAreExcluded)
{
  YAML::Node root = copy();
  root.remove("exclusions");
  const RobotConfig config = parseRobotConfig(root, model_);
  EXPECT_EQ(config.capsules.excluded.size(), 7u);
  EXPECT_EQ(config.capsules.pairs.size(), 21u);
}

TEST_F(RobotConfigTest, YellowMayEqualWarning)
{
  EXPECT_NO_THROW(validateZones(Zones{0.05, 0.05, 0.003}, "zones"));
  EXPECT_THROW(validateZones(Zones{0.1, 0.05, 0.05}, "zones"), ConfigError);
  EXPECT_THROW(validateZones(Zones{0.1, 0.05, 0.0}, "zones"), ConfigError);
  EXPECT_THROW(validateZones(Zones{0.1, 0.05, std::nan("")}, "zones"), ConfigError);
}

TEST(ShippedHumanoid, UrdfAndYamlLoadAndTheCapsulesCoverEveryCollisionLink)
{
  const std::string urdf_path = kSourceDir + "/urdf/humanoid.urdf";
  const KinematicModel model = KinematicModel::fromUrdfFile(urdf_path);
  const RobotConfig config = parseRobotConfig(loadYamlFile(kSourceDir + "/config/humanoid.yaml"), model);
  // The paper's zones (Section V).
  EXPECT_DOUBLE_EQ(config.zones.warning_zone, 0.100);
  EXPECT_DOUBLE_EQ(config.zones.yellow_zone, 0.050);
  EXPECT_DOUBLE_EQ(config.zones.red_zone, 0.003);
  // 21 DOF (paper Section IV) and the two arm effectors on the wrist frames.
  EXPECT_EQ(model.dofCount(), 21);
  std::set<std::pair<std::string, std::string>> effectors;
  for (const Effector& effector : config.effectors)
    effectors.emplace(effector.name, effector.frame);
  EXPECT_EQ(effectors.count({"left_arm", "l_wrist"}), 1u);
  EXPECT_EQ(effectors.count({"right_arm", "r_wrist"}), 1u);
  EXPECT_FALSE(config.capsules.pairs.empty());

  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_path);
  ASSERT_TRUE(urdf);
  int links_with_collision = 0;
  for (const auto& entry : urdf->links_)
  {
    const urdf::LinkSharedPtr& link = entry.second;
    if (!link->collision && link->collision_array.empty())
      continue;
    ++links_with_collision;
    EXPECT_GE(config.capsules.segmentIndex(link->name), 0) << "link " << link->name << " has collision geometry but no segment";
  }
  EXPECT_GT(links_with_collision, 0);
}

// ---------------------------------------------------------------------------------------------
// Refusals: one test each; the message starts with the path of the entry.

TEST_F(RobotConfigTest, RefusesADocumentThatIsNotAMap)
{
  EXPECT_THAT(refusal(YAML::Load("[1, 2, 3]")), HasSubstr("must be a map"));
}

TEST_F(RobotConfigTest, RefusesMissingZones)
{
  YAML::Node root = copy();
  root.remove("zones");
  EXPECT_THAT(refusal(root), StartsWith("zones: missing"));
}

TEST_F(RobotConfigTest, RefusesAMissingZoneField)
{
  YAML::Node root = copy();
  root["zones"].remove("red");
  EXPECT_THAT(refusal(root), StartsWith("zones.red: missing"));
}

TEST_F(RobotConfigTest, RefusesRedAboveYellow)
{
  YAML::Node root = copy();
  root["zones"]["red"] = 0.05;
  root["zones"]["yellow"] = 0.03;
  EXPECT_EQ(refusal(root), "zones: need 0 < red < yellow <= warning, got red 0.05 yellow 0.03 warning 0.1");
}

TEST_F(RobotConfigTest, RefusesYellowAboveWarning)
{
  YAML::Node root = copy();
  root["zones"]["yellow"] = 0.2;
  EXPECT_THAT(refusal(root), StartsWith("zones: need 0 < red < yellow <= warning, got red 0.003 yellow 0.2"));
}

TEST_F(RobotConfigTest, RefusesANonPositiveRedZone)
{
  YAML::Node root = copy();
  root["zones"]["red"] = 0.0;
  EXPECT_THAT(refusal(root), StartsWith("zones: need 0 < red"));
}

TEST_F(RobotConfigTest, RefusesAZoneThatIsNotANumber)
{
  YAML::Node root = copy();
  root["zones"]["warning"] = "far";
  EXPECT_THAT(refusal(root), StartsWith("zones.warning: must be a number, got 'far'"));
}

TEST_F(RobotConfigTest, RefusesANonFiniteZone)
{
  YAML::Node root = copy();
  root["zones"]["yellow"] = YAML::Load(".nan");
  EXPECT_THAT(refusal(root), StartsWith("zones.yellow: must be a finite number"));
}

TEST_F(RobotConfigTest, RefusesAnUnknownZoneKey)
{
  YAML::Node root = copy();
  root["zones"]["orange"] = 0.07;
  EXPECT_THAT(refusal(root), StartsWith("zones.orange: unknown key"));
}

TEST_F(RobotConfigTest, RefusesMissingSegments)
{
  YAML::Node root = copy();
  root.remove("segments");
  EXPECT_THAT(refusal(root), StartsWith("segments: missing"));
}

TEST_F(RobotConfigTest, RefusesSegmentsThatAreNotAList)
{
  YAML::Node root = copy();
  root["segments"] = "column";
  EXPECT_THAT(refusal(root), StartsWith("segments: must be a list"));
}

TEST_F(RobotConfigTest, RefusesASegmentWithoutLink)
{
  YAML::Node root = copy();
  root["segments"][2].remove("link");
  EXPECT_THAT(refusal(root), StartsWith("segments[2].link: missing"));
}

TEST_F(RobotConfigTest, RefusesAnUnknownSegmentLink)
{
  YAML::Node root = copy();
  root["segments"][3]["link"] = "l_elbw";
  EXPECT_EQ(refusal(root), "segments[3].link: unknown link 'l_elbw'");
}

TEST_F(RobotConfigTest, RefusesADuplicateSegment)
{
  YAML::Node root = copy();
  root["segments"][4]["link"] = "upper_arm";
  const std::string message = refusal(root);
  EXPECT_THAT(message, StartsWith("segments[4] (upper_arm).link: duplicate segment"));
  EXPECT_THAT(message, HasSubstr("segments[2]"));
}

TEST_F(RobotConfigTest, RefusesAMissingCoarsePrimitive)
{
  YAML::Node root = copy();
  root["segments"][0].remove("coarse");
  EXPECT_EQ(refusal(root), "segments[0] (column).coarse: missing");
}

TEST_F(RobotConfigTest, RefusesANegativeRadius)
{
  YAML::Node root = copy();
  root["segments"][3]["coarse"]["radius"] = -0.01;
  EXPECT_EQ(refusal(root), "segments[3] (forearm).coarse.radius: must be > 0, got -0.01");
}

TEST_F(RobotConfigTest, RefusesAZeroRadius)
{
  YAML::Node root = copy();
  root["segments"][5]["coarse"]["radius"] = 0;
  EXPECT_EQ(refusal(root), "segments[5] (head).coarse.radius: must be > 0, got 0");
}

TEST_F(RobotConfigTest, RefusesABadFineRadius)
{
  YAML::Node root = copy();
  root["segments"][1]["fine"][1]["radius"] = -0.2;
  EXPECT_THAT(refusal(root), StartsWith("segments[1] (body).fine[1].radius: must be > 0, got -0.2"));
}

TEST_F(RobotConfigTest, RefusesMoreThanTenFinePrimitives)
{
  YAML::Node root = copy();
  YAML::Node fine(YAML::NodeType::Sequence);
  for (int i = 0; i < kMaxFinePrimitives + 1; ++i)
    fine.push_back(capsule(0.01));
  root["segments"][1]["fine"] = fine;
  EXPECT_EQ(refusal(root), "segments[1] (body).fine: at most 10 primitives, got 11");
}

TEST_F(RobotConfigTest, AcceptsExactlyTenFinePrimitives)
{
  YAML::Node root = copy();
  YAML::Node fine(YAML::NodeType::Sequence);
  for (int i = 0; i < kMaxFinePrimitives; ++i)
    fine.push_back(capsule(0.01));
  root["segments"][1]["fine"] = fine;
  EXPECT_EQ(parseRobotConfig(root, model_).capsules.segments[1].fine.size(), 10u);
}

// The warning-zone switch from the coarse to the fine layer is safe only if each coarse
// primitive contains its fine ones: a user YAML where one sticks out is refused, naming it.
TEST_F(RobotConfigTest, RefusesAFinePrimitiveOutsideTheCoarseOne)
{
  YAML::Node root = copy();
  // body: coarse capsule z 0..0.4, radius 0.15; the fine sphere at z 0.3 grows past it.
  root["segments"][1]["fine"][1]["radius"] = 0.16;
  EXPECT_THAT(refusal(root), StartsWith("segments[1] (body).fine[1]: sticks out of the coarse primitive by 0.01"));
  root = copy();
  root["segments"][1]["fine"][0]["b"] = std::vector<double>{0, 0, 0.6};  // past the coarse end
  EXPECT_THAT(refusal(root), StartsWith("segments[1] (body).fine[0]: sticks out of the coarse primitive"));
  // Touching it from inside is contained.
  root = copy();
  root["segments"][1]["fine"][1]["radius"] = 0.15;
  EXPECT_NO_THROW(parseRobotConfig(root, model_));
}

TEST_F(RobotConfigTest, RefusesFineThatIsNotAList)
{
  YAML::Node root = copy();
  root["segments"][1]["fine"] = capsule(0.1);
  EXPECT_THAT(refusal(root), StartsWith("segments[1] (body).fine: must be a list"));
}

TEST_F(RobotConfigTest, RefusesAnUnknownPrimitiveType)
{
  YAML::Node root = copy();
  root["segments"][1]["coarse"]["type"] = "box";
  const std::string message = refusal(root);
  EXPECT_THAT(message, StartsWith("segments[1] (body).coarse.type: unknown primitive type 'box'"));
}

TEST_F(RobotConfigTest, RefusesAPrimitiveWithoutType)
{
  YAML::Node root = copy();
  root["segments"][1]["fine"][0].remove("type");
  EXPECT_EQ(refusal(root), "segments[1] (body).fine[0].type: missing");
}

TEST_F(RobotConfigTest, RefusesACapsuleWithoutEndPoint)
{
  YAML::Node root = copy();
  root["segments"][0]["coarse"].remove("b");
  EXPECT_EQ(refusal(root), "segments[0] (column).coarse.b: missing");
}

TEST_F(RobotConfigTest, RefusesASphereWithoutCenter)
{
  YAML::Node root = copy();
  root["segments"][4]["coarse"].remove("center");
  EXPECT_EQ(refusal(root), "segments[4] (hand).coarse.center: missing");
}

TEST_F(RobotConfigTest, RefusesAPointWithTwoCoordinates)
{
  YAML::Node root = copy();
  root["segments"][0]["coarse"]["a"] = std::vector<double>{0, 0};
  EXPECT_THAT(refusal(root), StartsWith("segments[0] (column).coarse.a: must be a list of three numbers"));
}

TEST_F(RobotConfigTest, RefusesACoordinateThatIsNotANumber)
{
  YAML::Node root = copy();
  root["segments"][0]["coarse"]["b"][2] = "x";
  EXPECT_EQ(refusal(root), "segments[0] (column).coarse.b[2]: must be a number, got 'x'");
}

TEST_F(RobotConfigTest, RefusesAKeyThePrimitiveDoesNotHave)
{
  // A capsule given a sphere's centre: a mix-up that would otherwise pass unnoticed.
  YAML::Node root = copy();
  root["segments"][0]["coarse"]["center"] = std::vector<double>{0, 0, 0};
  EXPECT_THAT(refusal(root), StartsWith("segments[0] (column).coarse.center: unknown key"));
}

TEST_F(RobotConfigTest, RefusesAMisspeltSegmentKey)
{
  YAML::Node root = copy();
  root["segments"][3]["fnie"] = root["segments"][3]["fine"];
  root["segments"][3].remove("fine");
  EXPECT_THAT(refusal(root), StartsWith("segments[3] (forearm).fnie: unknown key"));
}

TEST_F(RobotConfigTest, RefusesAnExclusionWithAnUnknownLink)
{
  YAML::Node root = copy();
  root["exclusions"][1][1] = "l_elbw";
  EXPECT_EQ(refusal(root), "exclusions[1]: unknown link 'l_elbw'");
}

TEST_F(RobotConfigTest, RefusesAnExclusionOfALinkWithoutSegment)
{
  YAML::Node root = copy();
  root["exclusions"][0][0] = "tool";
  EXPECT_EQ(refusal(root), "exclusions[0]: link 'tool' has no segment");
}

TEST_F(RobotConfigTest, RefusesAnExclusionThatIsNotAPair)
{
  YAML::Node root = copy();
  root["exclusions"][1].push_back("column");
  EXPECT_THAT(refusal(root), StartsWith("exclusions[1]: must be a pair of link names"));
}

TEST_F(RobotConfigTest, RefusesAnExclusionOfALinkWithItself)
{
  YAML::Node root = copy();
  root["exclusions"][0][1] = "body";
  EXPECT_THAT(refusal(root), StartsWith("exclusions[0]: a pair needs two different links"));
}

TEST_F(RobotConfigTest, RefusesMissingEffectors)
{
  YAML::Node root = copy();
  root.remove("effectors");
  EXPECT_THAT(refusal(root), StartsWith("effectors: missing"));
}

TEST_F(RobotConfigTest, RefusesAnEffectorWithAnUnknownFrame)
{
  YAML::Node root = copy();
  root["effectors"][0]["frame"] = "l_wrst";
  EXPECT_EQ(refusal(root), "effectors[0] (arm).frame: unknown link 'l_wrst'");
}

TEST_F(RobotConfigTest, RefusesAnEffectorWithoutName)
{
  YAML::Node root = copy();
  root["effectors"][1].remove("name");
  EXPECT_EQ(refusal(root), "effectors[1].name: missing");
}

TEST_F(RobotConfigTest, RefusesADuplicateEffectorName)
{
  YAML::Node root = copy();
  root["effectors"][1]["name"] = "arm";
  EXPECT_THAT(refusal(root), StartsWith("effectors[1] (arm).name: duplicate effector"));
}

TEST_F(RobotConfigTest, RefusesADuplicateEffectorFrame)
{
  YAML::Node root = copy();
  root["effectors"][1]["frame"] = "tool";
  EXPECT_THAT(refusal(root), StartsWith("effectors[1] (gaze).frame: duplicate effector"));
}

TEST_F(RobotConfigTest, RefusesAnEffectorNameThatCannotNameATopic)
{
  YAML::Node root = copy();
  root["effectors"][0]["name"] = "left arm";
  EXPECT_THAT(refusal(root), StartsWith("effectors[0] (left arm).name: must be a letter"));
}

TEST_F(RobotConfigTest, RefusesARestPostureOfAnUnknownJoint)
{
  YAML::Node root = copy();
  root["rest_posture"]["l_elbw"] = 0.1;
  EXPECT_EQ(refusal(root), "rest_posture.l_elbw: unknown joint");
}

TEST_F(RobotConfigTest, RefusesARestPostureOfAMimicJoint)
{
  YAML::Node root = copy();
  root["rest_posture"]["finger_right"] = -0.01;
  EXPECT_THAT(refusal(root), StartsWith("rest_posture.finger_right: not an independent DOF"));
}

TEST_F(RobotConfigTest, RefusesARestPostureOutsideTheLimits)
{
  YAML::Node root = copy();
  root["rest_posture"]["shoulder"] = 3.0;
  EXPECT_EQ(refusal(root), "rest_posture.shoulder: 3 is outside the joint limits [-1.5, 2.5]");
}

TEST_F(RobotConfigTest, RefusesARestPostureThatIsNotANumber)
{
  YAML::Node root = copy();
  root["rest_posture"]["elbow"] = "bent";
  EXPECT_EQ(refusal(root), "rest_posture.elbow: must be a number, got 'bent'");
}

TEST_F(RobotConfigTest, RefusesARestPostureThatIsNotAMap)
{
  YAML::Node root = copy();
  root["rest_posture"] = std::vector<double>{0.1, 0.2};
  EXPECT_THAT(refusal(root), StartsWith("rest_posture: must be a map"));
}

// ---------------------------------------------------------------------------------------------
// The file loader and the config_util helpers

TEST(LoadYamlFile, ReportsASyntaxErrorWithFileAndLine)
{
  const std::string path = kSourceDir + "/test/data/bad_yaml/syntax_error.yaml";
  try
  {
    loadYamlFile(path);
    FAIL() << "accepted a YAML syntax error";
  }
  catch (const ConfigError& e)
  {
    // The flow map opened on line 4 is never closed; yaml-cpp notices at line 5.
    EXPECT_THAT(e.what(), StartsWith(path + ":5:"));
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  }
}

TEST(LoadYamlFile, ReportsAMissingFile)
{
  const std::string path = kSourceDir + "/test/data/no_such_file.yaml";
  EXPECT_THROW(loadYamlFile(path), ConfigError);
  try
  {
    loadYamlFile(path);
  }
  catch (const ConfigError& e)
  {
    EXPECT_THAT(e.what(), StartsWith(path + ": cannot read"));
  }
}

// The message of the ConfigError that `call` throws, or "no error".
template <typename Call>
std::string configErrorOf(Call&& call)
{
  try
  {
    call();
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return "no error";
}

TEST(ConfigUtil, ReadsAndRefusesValues)
{
  const YAML::Node node = YAML::Load("{x: 1.5, neg: -2, zero: 0, word: hello, flag: true, v: [1, 2, 3], nan: .nan}");
  EXPECT_EQ(joinPath("", "a"), "a");
  EXPECT_EQ(joinPath("a", "b"), "a.b");
  EXPECT_DOUBLE_EQ(requireDouble(node, "x", "gains"), 1.5);
  EXPECT_DOUBLE_EQ(requirePositive(node, "x", "gains"), 1.5);
  EXPECT_DOUBLE_EQ(requireNonNegative(node, "zero", "gains"), 0.0);
  EXPECT_DOUBLE_EQ(optionalDouble(node, "absent", "gains", 4.0), 4.0);
  EXPECT_DOUBLE_EQ(optionalDouble(node, "neg", "gains", 4.0), -2.0);
  EXPECT_EQ(requireString(node, "word", "gains"), "hello");
  EXPECT_TRUE(requireBool(node, "flag", "gains"));
  EXPECT_EQ(requireVector3(node, "v", "gains"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(mapKeys(node, "gains"), (std::vector<std::string>{"x", "neg", "zero", "word", "flag", "v", "nan"}));

  EXPECT_EQ(configErrorOf([&] { requireDouble(node, "absent", "gains"); }), "gains.absent: missing");
  EXPECT_EQ(configErrorOf([&] { requirePositive(node, "zero", "gains"); }), "gains.zero: must be > 0, got 0");
  EXPECT_EQ(configErrorOf([&] { requireNonNegative(node, "neg", "gains"); }), "gains.neg: must be >= 0, got -2");
  EXPECT_EQ(configErrorOf([&] { requireDouble(node, "word", "gains"); }), "gains.word: must be a number, got 'hello'");
  EXPECT_THAT(configErrorOf([&] { requireDouble(node, "nan", "gains"); }), StartsWith("gains.nan: must be a finite number"));
  EXPECT_THAT(configErrorOf([&] { optionalDouble(node, "word", "gains", 1.0); }), StartsWith("gains.word: must be a number"));
  EXPECT_THAT(configErrorOf([&] { requireBool(node, "word", "gains"); }), StartsWith("gains.word: must be true or false"));
  EXPECT_THAT(configErrorOf([&] { requireString(node, "v", "gains"); }), StartsWith("gains.v: must be a string"));
  EXPECT_THAT(configErrorOf([&] { requireVector3(node, "x", "gains"); }), StartsWith("gains.x: must be a list of three numbers"));
  EXPECT_THAT(configErrorOf([&] { requireNode(node["x"], "y", "gains.x"); }), StartsWith("gains.x: must be a map"));
  EXPECT_THAT(configErrorOf([&] { mapKeys(node["v"], "gains.v"); }), StartsWith("gains.v: must be a map"));
}

TEST(ConfigUtil, CommandLineNumbersAndPeriodTolerances)
{
  EXPECT_DOUBLE_EQ(parseNumberArgument("--n", "120", 0, 1000), 120.0);
  EXPECT_DOUBLE_EQ(parseNumberArgument("--n", "0", 0, 1000), 0.0);
  EXPECT_DOUBLE_EQ(parseNumberArgument("--n", "1e3", 0, 1000), 1000.0);
  EXPECT_DOUBLE_EQ(parsePositiveArgument("--rate", "1000.5"), 1000.5);
  EXPECT_DOUBLE_EQ(parseWholeNumberArgument("--seed", "4294967295", 0, 4294967295.0), 4294967295.0);
  EXPECT_EQ(configErrorOf([&] { parseWholeNumberArgument("--samples", "1.5", 1, 1e7); }),
            "--samples: expected a whole number in [1, 10000000], got '1.5'");
  EXPECT_EQ(configErrorOf([&] { parseWholeNumberArgument("--samples", "0", 1, 1e7); }),
            "--samples: expected a number in [1, 10000000], got '0'");
  EXPECT_EQ(configErrorOf([&] { parseNumberArgument("--n", "1001", 0, 1000); }),
            "--n: expected a number in [0, 1000], got '1001'");
  EXPECT_EQ(configErrorOf([&] { parseNumberArgument("--n", "-1", 0, 1000); }), "--n: expected a number in [0, 1000], got '-1'");
  // Trailing text, empty, non-finite: refused, never read as far as it goes.
  for (const char* bad : { "12x", "", " ", "nan", "inf", "1e999", "0x" })
  {
    EXPECT_EQ(configErrorOf([&] { parseNumberArgument("--n", bad, 0, 1e9); }),
              std::string("--n: expected a number in [0, 1000000000], got '") + bad + "'");
    EXPECT_EQ(configErrorOf([&] { parsePositiveArgument("--rate", bad); }),
              std::string("--rate: expected a number > 0, got '") + bad + "'");
  }
  EXPECT_EQ(configErrorOf([&] { parsePositiveArgument("--rate", "0"); }), "--rate: expected a number > 0, got '0'");
  EXPECT_EQ(configErrorOf([&] { parsePositiveArgument("--rate", "-3"); }), "--rate: expected a number > 0, got '-3'");

  EXPECT_EQ(configErrorOf([] { checkPeriodTolerances(1.5, "d", 10.0, "s"); }), "no error");
  EXPECT_EQ(configErrorOf([] { checkPeriodTolerances(1.0, "/probe/deadline_tolerance", 10.0, "/probe/stall_tolerance"); }),
            "/probe/deadline_tolerance: must be > 1 (control periods), got 1");
  EXPECT_EQ(configErrorOf([] { checkPeriodTolerances(2.0, "/probe/deadline_tolerance", 2.0, "/probe/stall_tolerance"); }),
            "/probe/stall_tolerance: must be > deadline_tolerance 2 (control periods), got 2");
  EXPECT_THAT(configErrorOf([] { checkPeriodTolerances(std::numeric_limits<double>::infinity(), "d", 10.0, "s"); }),
              StartsWith("d: must be > 1"));
  EXPECT_THAT(configErrorOf([] { checkPeriodTolerances(1.5, "d", std::numeric_limits<double>::quiet_NaN(), "s"); }),
              StartsWith("s: must be > deadline_tolerance"));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
