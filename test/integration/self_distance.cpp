// rostest of SelfDistanceNodelet over real topics: this node publishes joint_states and
// checks self_distance, the markers on sca/markers and the check_configuration service.
#include <self_collision_avoidance/CheckConfiguration.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
const ros::Duration kAnswerTimeout(20.0);  // s, generous: the machine may be loaded

// The zone colours by name (free green, warning orange, yellow yellow, red red); a
// marker's colour is classified as the nearest of these.
const char* colourName(const std_msgs::ColorRGBA& c)
{
  struct Reference
  {
    const char* name;
    float r, g, b;
  };
  static const std::array<Reference, 4> refs = { { { "green", 0.0f, 1.0f, 0.0f },
                                                   { "orange", 1.0f, 0.5f, 0.0f },
                                                   { "yellow", 1.0f, 1.0f, 0.0f },
                                                   { "red", 1.0f, 0.0f, 0.0f } } };
  const char* best = "none";
  float best_d = 1e9f;
  for (const Reference& ref : refs)
  {
    const float d = (c.r - ref.r) * (c.r - ref.r) + (c.g - ref.g) * (c.g - ref.g) + (c.b - ref.b) * (c.b - ref.b);
    if (d < best_d)
      best_d = d, best = ref.name;
  }
  return best;
}

const char* zoneColourName(std::uint8_t zone)
{
  switch (zone)
  {
    case SelfDistance::FREE:
      return "green";
    case SelfDistance::WARNING:
      return "orange";
    case SelfDistance::YELLOW:
      return "yellow";
    default:
      return "red";
  }
}

class Harness
{
public:
  Harness()
  {
    LoadedRobot robot = loadRobot(nh_);
    model_ = robot.model;
    config_ = robot.config;
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>(names::kJointStates, 10);
    distance_sub_ = nh_.subscribe(names::kSelfDistance, 100, &Harness::distanceCallback, this);
    marker_sub_ = nh_.subscribe(names::kMarkers, 100, &Harness::markerCallback, this);
    check_client_ = nh_.serviceClient<CheckConfiguration>(names::kCheckConfiguration);
    diagnostics_sub_ = nh_.subscribe("/diagnostics", 100, &Harness::diagnosticsCallback, this);
  }

  // The latest diagnostic status whose name contains `name`, waiting up to the timeout.
  bool diagnostic(const std::string& name, diagnostic_msgs::DiagnosticStatus& out)
  {
    const ros::Time deadline = ros::Time::now() + kAnswerTimeout;
    while (ros::ok() && ros::Time::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto it = diagnostics_.rbegin(); it != diagnostics_.rend(); ++it)
          if (it->name.find(name) != std::string::npos)
          {
            out = *it;
            return true;
          }
      }
      ros::Duration(0.1).sleep();
    }
    return false;
  }

  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }

  Eigen::VectorXd rest() const { return config_.rest_posture; }

  // The forearm against the thigh: the rest posture with l_shoulder_pitch 0.1, l_shoulder_roll 0,
  // l_shoulder_yaw 0, l_elbow -0.4. Found on the core by a grid search from the rest posture over
  // l_shoulder_pitch [-1, 1], l_shoulder_roll [-0.5, 0.8] (steps 0.05) and l_elbow [-1.5, 0]
  // (step 0.1) for the nearest pair l_forearm-l_thigh closest to 20 mm; checked on the core by
  // test/unit/self_distance_test.cpp (HumanoidForearmAgainstThigh).
  Eigen::VectorXd forearmAgainstThigh() const
  {
    Eigen::VectorXd q = rest();
    set(q, "l_shoulder_pitch", 0.1);
    set(q, "l_shoulder_roll", 0.0);
    set(q, "l_shoulder_yaw", 0.0);
    set(q, "l_elbow", -0.4);
    return q;
  }

  void set(Eigen::VectorXd& q, const std::string& dof, double value) const
  {
    const int i = model_->dofIndex(dof);
    if (i < 0)
      throw std::runtime_error("the robot has no DOF " + dof);
    q[i] = value;
  }

  // A joint state of q: names in model order, or reversed with an extra joint the model does not
  // have (the nodelet must accept any order and ignore unknown joints), optionally without `drop`.
  sensor_msgs::JointState jointState(const Eigen::VectorXd& q, bool reversed = false, const std::string& drop = "") const
  {
    sensor_msgs::JointState msg;
    for (int i = 0; i < model_->dofCount(); ++i)
    {
      if (model_->dofs()[i].name == drop)
        continue;
      msg.name.push_back(model_->dofs()[i].name);
      msg.position.push_back(q[i]);
    }
    if (reversed)
    {
      std::reverse(msg.name.begin(), msg.name.end());
      std::reverse(msg.position.begin(), msg.position.end());
      msg.name.push_back("not_a_joint_of_the_model");
      msg.position.push_back(0.25);
    }
    return msg;
  }

  ros::Time uniqueStamp()
  {
    ros::Time now = ros::Time::now();
    if (now <= last_stamp_)
      now = last_stamp_ + ros::Duration(0, 1000);
    last_stamp_ = now;
    return now;
  }

  // Publishes `msg` (with a fresh stamp) until a self_distance message with that stamp arrives.
  bool compute(sensor_msgs::JointState msg, SelfDistance& out)
  {
    // Each try with a new stamp: the nodelet refuses a repeated stamp, and an answer
    // to an earlier try may have been published before this node's subscription was connected.
    std::set<ros::Time> sent;
    const ros::Time deadline = ros::Time::now() + kAnswerTimeout;
    while (ros::ok() && ros::Time::now() < deadline)
    {
      msg.header.stamp = uniqueStamp();
      sent.insert(msg.header.stamp);
      joint_pub_.publish(msg);
      for (int i = 0; i < 20; ++i)
      {
        ros::Duration(0.005).sleep();
        std::lock_guard<std::mutex> lock(mutex_);
        for (const SelfDistance::ConstPtr& d : distances_)
          if (sent.count(d->header.stamp))
          {
            out = *d;
            return true;
          }
      }
    }
    return false;
  }

  // True if a self_distance message stamped `stamp` arrived.
  bool answered(const ros::Time& stamp)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::any_of(distances_.begin(), distances_.end(),
                       [&](const SelfDistance::ConstPtr& d) { return d->header.stamp == stamp; });
  }

  void publish(sensor_msgs::JointState msg) { joint_pub_.publish(msg); }

  bool check(const sensor_msgs::JointState& js, CheckConfiguration::Response& response)
  {
    if (!check_client_.waitForExistence(kAnswerTimeout))
      return false;
    CheckConfiguration srv;
    srv.request.joint_state = js;
    if (!check_client_.call(srv))
      return false;
    response = srv.response;
    return true;
  }

  // Publishes q at `rate` Hz for `duration` s and returns the MarkerArrays received meanwhile
  // whose distance markers carry one of the stamps published.
  std::vector<visualization_msgs::MarkerArray::ConstPtr> markersWhilePublishing(const Eigen::VectorXd& q, double rate,
                                                                                double duration, int* total = nullptr)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      markers_.clear();
    }
    std::set<ros::Time> stamps;
    sensor_msgs::JointState msg = jointState(q);
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(duration);
    ros::WallRate loop(rate);
    while (ros::ok() && ros::WallTime::now() < end)
    {
      msg.header.stamp = uniqueStamp();
      stamps.insert(msg.header.stamp);
      joint_pub_.publish(msg);
      loop.sleep();
    }
    ros::Duration(0.2).sleep();  // the last ones in flight
    std::lock_guard<std::mutex> lock(mutex_);
    if (total)
      *total = static_cast<int>(markers_.size());
    std::vector<visualization_msgs::MarkerArray::ConstPtr> result;
    for (const auto& array : markers_)
      for (const visualization_msgs::Marker& m : array->markers)
        if (m.ns == "distances" && m.action == visualization_msgs::Marker::ADD && stamps.count(m.header.stamp))
        {
          result.push_back(array);
          break;
        }
    return result;
  }

  bool waitForMarkerSubscription()
  {
    const ros::Time deadline = ros::Time::now() + kAnswerTimeout;
    while (ros::ok() && ros::Time::now() < deadline && marker_sub_.getNumPublishers() == 0)
      ros::Duration(0.05).sleep();
    return marker_sub_.getNumPublishers() > 0;
  }

private:
  void distanceCallback(const SelfDistance::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    distances_.push_back(msg);
    if (distances_.size() > 1000)
      distances_.erase(distances_.begin(), distances_.begin() + 500);
  }
  void diagnosticsCallback(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const diagnostic_msgs::DiagnosticStatus& status : msg->status)
      diagnostics_.push_back(status);
  }
  void markerCallback(const visualization_msgs::MarkerArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    markers_.push_back(msg);
  }

  ros::NodeHandle nh_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  ros::Publisher joint_pub_;
  ros::Subscriber distance_sub_;
  ros::Subscriber marker_sub_;
  ros::ServiceClient check_client_;
  ros::Subscriber diagnostics_sub_;
  ros::Time last_stamp_;
  std::mutex mutex_;
  std::vector<SelfDistance::ConstPtr> distances_;
  std::vector<visualization_msgs::MarkerArray::ConstPtr> markers_;
  std::vector<diagnostic_msgs::DiagnosticStatus> diagnostics_;
};

Harness* harness = nullptr;

bool isPair(const std::string& a, const std::string& b, const std::string& x, const std::string& y)
{
  return (a == x && b == y) || (a == y && b == x);
}

void expectWellFormed(const SelfDistance& d)
{
  const Harness& h = *harness;
  EXPECT_EQ(d.header.frame_id, h.model().linkName(h.model().rootLink()));
  EXPECT_EQ(d.coarse_evaluations, h.config().capsules.pairs.size());
  EXPECT_EQ(d.minimum.distance, d.min_distance);
  EXPECT_EQ(d.minimum.link_a, d.min_link_a);
  EXPECT_EQ(d.minimum.link_b, d.min_link_b);
  const double p = std::sqrt(d.min_vector.x * d.min_vector.x + d.min_vector.y * d.min_vector.y +
                             d.min_vector.z * d.min_vector.z);
  EXPECT_NEAR(p, std::max(d.min_distance, 0.0), 1e-9);
  EXPECT_EQ(d.zone, static_cast<std::uint8_t>(h.config().zones.classify(d.min_distance)));
  ASSERT_EQ(d.joint_state.name.size(), static_cast<std::size_t>(h.model().dofCount()));
  for (const SegmentPairDistance& pair : d.pairs)
  {
    EXPECT_EQ(pair.layer, SegmentPairDistance::FINE);
    const double n = std::sqrt(pair.normal.x * pair.normal.x + pair.normal.y * pair.normal.y +
                               pair.normal.z * pair.normal.z);
    EXPECT_NEAR(n, 1.0, 1e-9);
    const double dx = pair.point_b.x - pair.point_a.x, dy = pair.point_b.y - pair.point_a.y,
                 dz = pair.point_b.z - pair.point_a.z;
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), std::abs(pair.distance), 1e-9);
  }
}

TEST(SelfDistanceNodelet, RestPostureIsOutsideTheYellowZone)
{
  // The humanoid has no posture in zone FREE: its head sphere is always ~94 mm from the upper
  // arms' shoulder ends. The rest posture must be outside the yellow zone (config/humanoid.yaml).
  SelfDistance d;
  ASSERT_TRUE(harness->compute(harness->jointState(harness->rest()), d)) << "no self_distance answer";
  expectWellFormed(d);
  EXPECT_TRUE(d.zone == SelfDistance::FREE || d.zone == SelfDistance::WARNING) << "zone " << int(d.zone);
  EXPECT_GE(d.min_distance, harness->config().zones.yellow_zone);
  for (std::size_t i = 0; i < d.joint_state.name.size(); ++i)
    EXPECT_DOUBLE_EQ(d.joint_state.position[i], harness->rest()[harness->model().dofIndex(d.joint_state.name[i])]);
}

TEST(SelfDistanceNodelet, ForearmAgainstThighIsYellowWithThatPair)
{
  SelfDistance d;
  ASSERT_TRUE(harness->compute(harness->jointState(harness->forearmAgainstThigh()), d));
  expectWellFormed(d);
  EXPECT_TRUE(d.zone == SelfDistance::YELLOW || d.zone == SelfDistance::RED) << "zone " << int(d.zone);
  EXPECT_TRUE(isPair(d.min_link_a, d.min_link_b, "l_forearm", "l_thigh")) << d.min_link_a << " - " << d.min_link_b;
  EXPECT_GE(d.pairs.size(), 1u);
}

TEST(SelfDistanceNodelet, JointStatesInAnyOrderAndMissingJointsRefused)
{
  const Eigen::VectorXd q = harness->forearmAgainstThigh();
  SelfDistance ordered, reversed;
  ASSERT_TRUE(harness->compute(harness->jointState(q), ordered));
  ASSERT_TRUE(harness->compute(harness->jointState(q, true), reversed));
  EXPECT_EQ(ordered.min_distance, reversed.min_distance);
  EXPECT_EQ(ordered.min_link_a, reversed.min_link_a);
  EXPECT_EQ(ordered.pairs.size(), reversed.pairs.size());

  // A message without l_elbow gets no answer (the nodelet refuses it with an error).
  sensor_msgs::JointState missing = harness->jointState(q, false, "l_elbow");
  missing.header.stamp = harness->uniqueStamp();
  for (int i = 0; i < 10; ++i)
  {
    harness->publish(missing);
    ros::Duration(0.05).sleep();
  }
  // A complete message after it is answered, so the refused one had its chance to arrive.
  SelfDistance after;
  ASSERT_TRUE(harness->compute(harness->jointState(q), after));
  EXPECT_FALSE(harness->answered(missing.header.stamp));
}

TEST(SelfDistanceNodelet, CheckConfigurationAnswersAsTheTopic)
{
  for (const Eigen::VectorXd& q : { harness->rest(), harness->forearmAgainstThigh() })
  {
    SelfDistance topic;
    ASSERT_TRUE(harness->compute(harness->jointState(q), topic));
    CheckConfiguration::Response service;
    ASSERT_TRUE(harness->check(harness->jointState(q, true), service)) << "check_configuration unavailable";
    EXPECT_TRUE(service.success) << service.message;
    EXPECT_EQ(service.min_distance, topic.min_distance);
    EXPECT_EQ(service.zone, topic.zone);
    EXPECT_EQ(service.link_a, topic.min_link_a);
    EXPECT_EQ(service.link_b, topic.min_link_b);
  }
  CheckConfiguration::Response refused;
  ASSERT_TRUE(harness->check(harness->jointState(harness->rest(), false, "r_elbow"), refused));
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("r_elbow"), std::string::npos) << refused.message;
}

TEST(SelfDistanceNodelet, MarkersShowZonesAndDistances)
{
  ASSERT_TRUE(harness->waitForMarkerSubscription()) << "nobody publishes on sca/markers";
  SelfDistance rest;
  ASSERT_TRUE(harness->compute(harness->jointState(harness->rest()), rest));
  const Eigen::VectorXd q = harness->forearmAgainstThigh();
  SelfDistance d;
  ASSERT_TRUE(harness->compute(harness->jointState(q), d));

  // Joint states at 200 Hz for 3 s: MarkerArrays at most at marker_rate (30 Hz).
  int total = 0;
  const double duration = 3.0;
  const auto arrays = harness->markersWhilePublishing(q, 200.0, duration, &total);
  ASSERT_FALSE(arrays.empty()) << "no MarkerArray for the published posture (" << total << " arrays in all)";
  const double marker_rate = 30.0;  // config/humanoid.yaml self_distance.marker_rate
  EXPECT_LE(total, static_cast<int>(marker_rate * (duration + 0.2)) + 2);

  const visualization_msgs::MarkerArray& array = *arrays.back();
  std::set<std::string> coarse_frames, fine_frames;
  int arrows = 0, texts = 0;
  bool min_label = false;
  char expected_label[32];
  std::snprintf(expected_label, sizeof(expected_label), "%.1f mm", d.min_distance * 1000.0);
  for (const visualization_msgs::Marker& m : array.markers)
  {
    if (m.action != visualization_msgs::Marker::ADD)
      continue;
    if (m.ns == "coarse")
    {
      coarse_frames.insert(m.header.frame_id);
      EXPECT_TRUE(m.frame_locked);
      if (m.header.frame_id == "l_forearm" || m.header.frame_id == "l_thigh")
      {
        EXPECT_STREQ(colourName(m.color), zoneColourName(d.zone)) << m.header.frame_id;
      }
      if (m.header.frame_id == "r_foot")  // no pair of it is inside the warning zone
      {
        EXPECT_STREQ(colourName(m.color), "green");
      }
      EXPECT_TRUE(m.type == visualization_msgs::Marker::CYLINDER || m.type == visualization_msgs::Marker::SPHERE);
    }
    else if (m.ns == "fine")
    {
      fine_frames.insert(m.header.frame_id);
    }
    else if (m.ns == "distances")
    {
      if (m.type == visualization_msgs::Marker::ARROW)
      {
        ++arrows;
        EXPECT_EQ(m.points.size(), 2u);
      }
      if (m.type == visualization_msgs::Marker::TEXT_VIEW_FACING)
      {
        ++texts;
        min_label = min_label || m.text == expected_label;
      }
    }
  }
  // Every segment drawn on both layers, in its link frame.
  for (const Segment& s : harness->config().capsules.segments)
  {
    EXPECT_EQ(coarse_frames.count(s.link), 1u) << s.link;
    EXPECT_EQ(fine_frames.count(s.link), 1u) << s.link;
  }
  // An arrow and a label for every pair inside the warning zone; the nearest pair's label is
  // its distance in mm.
  EXPECT_EQ(arrows, static_cast<int>(d.pairs.size()));
  EXPECT_EQ(texts, static_cast<int>(d.pairs.size()));
  EXPECT_TRUE(min_label) << "no label '" << expected_label << "'";

  // Back to rest: fewer pairs inside the warning zone, so the extra distance markers (an arrow
  // and a label each) are deleted, once.
  ASSERT_LT(rest.pairs.size(), d.pairs.size());
  const auto rest_arrays = harness->markersWhilePublishing(harness->rest(), 50.0, 1.0);
  ASSERT_FALSE(rest_arrays.empty());
  int deleted = 0;
  for (const auto& a : rest_arrays)
    for (const visualization_msgs::Marker& m : a->markers)
      deleted += m.ns == "distances" && m.action == visualization_msgs::Marker::DELETE;
  EXPECT_EQ(deleted, 2 * static_cast<int>(d.pairs.size() - rest.pairs.size()));
}

TEST(SelfDistanceNodelet, DiagnosticsReportTheCycle)
{
  // Keep joint states coming at the forearm posture so that the report covers cycles of it.
  const Eigen::VectorXd q = harness->forearmAgainstThigh();
  SelfDistance d;
  ASSERT_TRUE(harness->compute(harness->jointState(q), d));
  harness->markersWhilePublishing(q, 50.0, 2.5);  // (markers ignored here)
  diagnostic_msgs::DiagnosticStatus status;
  ASSERT_TRUE(harness->diagnostic("self distance", status)) << "no diagnostics";
  std::map<std::string, std::string> values;
  for (const diagnostic_msgs::KeyValue& kv : status.values)
    values[kv.key] = kv.value;
  for (const char* key : { "cycle time mean (us)", "cycle time max (us)", "pairs evaluated coarse",
                           "fine narrow-phase calls", "minimum distance (m)", "zone" })
    EXPECT_EQ(values.count(key), 1u) << key;
  EXPECT_EQ(values["zone"], zoneName(static_cast<Zone>(d.zone)));
  EXPECT_EQ(std::stoul(values["pairs evaluated coarse"]), harness->config().capsules.pairs.size());
  EXPECT_EQ(std::stoul(values["fine narrow-phase calls"]), d.fine_evaluations);
  EXPECT_GT(std::stod(values["cycle time mean (us)"]), 0.0);
  EXPECT_EQ(status.level, d.zone == SelfDistance::RED ? diagnostic_msgs::DiagnosticStatus::ERROR
                                                      : diagnostic_msgs::DiagnosticStatus::WARN);  // yellow: WARN
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "self_distance_rostest");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  self_collision_avoidance::Harness harness;
  self_collision_avoidance::harness = &harness;
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
