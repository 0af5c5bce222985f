// rostest of launch/bringup.launch as a user starts it: the four nodelets in the one
// manager (its `list` service), every pipeline topic published by that manager and at its
// designed rate (the display copy of the joint states too), and the markers on sca/markers
// (zone capsules of the self distance, target spheres of the motion control, task-interval
// boxes of the avoidance).
//
// The rates are message counts over a window of wall time, against generous bounds (a loaded
// machine must not fail the test, a dead or a wrongly clocked topic must): the expected rates
// come from the parameters that set them (~control_rate as given to bringup.launch, the
// marker_rate entries of the robot YAML, robot_state_publisher's publish_frequency).
#include "avoidance_harness.h"

#include <self_collision_avoidance/SelfDistance.h>

#include <boost/function.hpp>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/NodeletList.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <set>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
// A topic counts as at its rate when measured within [kLowest, kHighest] x the expected rate.
// The upper bound catches a timer at the wrong rate (e.g. the config's instead of the launch
// argument's), the lower one a dead or stalling topic; both leave room for a heavily loaded
// machine, on which topics come at a fraction of their rate.
constexpr double kLowest = 0.1;
constexpr double kHighest = 1.25;
constexpr double kWindow = 5.0;           // s of wall time the messages are counted over
constexpr double kStartupTimeout = 60.0;  // s
constexpr double kReachTimeout = 30.0;   // s, generous (real time on a shared machine)
// The test's target: the paper's Fig. 5b case of config/demo_cases.yaml, inside the yellow zone,
// so that the task interval opens and its box is drawn.
const std::string kCase = "fig5b_inside_yellow";

double requireParam(const std::string& name)
{
  double value = 0.0;
  if (!ros::param::get(name, value))
    ADD_FAILURE() << "parameter " << name << " is not set";
  return value;
}

// Counts the messages of a topic (any type) from the moment start() is called.
class Counter
{
public:
  template <typename M>
  void subscribe(ros::NodeHandle& nh, const std::string& topic)
  {
    topic_ = topic;
    sub_ = nh.subscribe<M>(topic, 1000,
                           boost::function<void(const typename M::ConstPtr&)>([this](const typename M::ConstPtr&) { count(); }),
                           ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  void count()
  {
    ++total_;
    if (counting_)
      ++counted_;
  }
  void start() { counted_ = 0, counting_ = true; }
  void stop() { counting_ = false; }
  long counted() const { return counted_; }
  long total() const { return total_; }

private:
  std::string topic_;
  ros::Subscriber sub_;
  std::atomic<bool> counting_{false};
  std::atomic<long> counted_{0}, total_{0};
};

TEST(BringupTest, NodeletsTopicsRatesMarkers)
{
  AvoidanceHarness& harness = *new AvoidanceHarness();  // never destroyed: spinner threads
  ros::NodeHandle& nh = harness.nh();
  ros::NodeHandle pnh("~");
  std::string manager;
  pnh.param<std::string>("manager", manager, "/sca_manager");
  std::vector<std::string> nodelets;
  ASSERT_TRUE(pnh.getParam("nodelets", nodelets)) << "~nodelets (the names expected in the manager) not set";

  // Subscribe before anything is up, so that the latched and the first messages are seen.
  const double control_rate = requireParam("~control_rate");
  struct Expected
  {
    std::string topic;
    double rate;
  };
  // One self_distance per joint state, one avoidance cycle (joint_center, task_intervals,
  // avoidance_state) per self_distance, one command and one walk request per control cycle.
  const std::vector<Expected> topics = {
      {names::kJointStates, control_rate},   {names::kJointCommand, control_rate},
      {names::kWalkRequest, control_rate},   {names::kSelfDistance, control_rate},
      {names::kJointCenter, control_rate},   {names::kTaskIntervals, control_rate},
      {names::kAvoidanceState, control_rate}, {"tf", requireParam("/robot_state_publisher/publish_frequency")},
      {names::kDisplayJointStates, requireParam("/kinematic_sim/display_rate")}};
  std::map<std::string, Counter> counters;
  counters[names::kJointStates].subscribe<sensor_msgs::JointState>(nh, names::kJointStates);
  counters[names::kJointCommand].subscribe<sensor_msgs::JointState>(nh, names::kJointCommand);
  counters[names::kWalkRequest].subscribe<geometry_msgs::TwistStamped>(nh, names::kWalkRequest);
  counters[names::kSelfDistance].subscribe<SelfDistance>(nh, names::kSelfDistance);
  counters[names::kJointCenter].subscribe<sensor_msgs::JointState>(nh, names::kJointCenter);
  counters[names::kTaskIntervals].subscribe<TaskIntervals>(nh, names::kTaskIntervals);
  counters[names::kAvoidanceState].subscribe<AvoidanceState>(nh, names::kAvoidanceState);
  counters["tf"].subscribe<tf2_msgs::TFMessage>(nh, "tf");
  counters[names::kDisplayJointStates].subscribe<sensor_msgs::JointState>(nh, names::kDisplayJointStates);
  Counter& stop_counter = counters[names::kEmergencyStop];
  stop_counter.subscribe<std_msgs::Bool>(nh, names::kEmergencyStop);

  // Markers by namespace: messages carrying an ADD of that namespace.
  const std::string config = std::string("/") + names::kConfigParam;
  const std::map<std::string, double> marker_rates = {
      {"fine", requireParam(config + "/self_distance/marker_rate")},
      {"coarse", requireParam(config + "/self_distance/marker_rate")},
      {"targets", requireParam(config + "/motion_control/marker_rate")},
      {"task_intervals", requireParam(config + "/collision_avoidance/marker_rate")}};
  std::mutex marker_mutex;
  std::map<std::string, long> marker_counts;
  bool counting_markers = false;
  ros::Subscriber marker_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      names::kMarkers, 100,
      boost::function<void(const visualization_msgs::MarkerArray::ConstPtr&)>([&](const visualization_msgs::MarkerArray::ConstPtr& msg) {
        std::set<std::string> added;
        for (const visualization_msgs::Marker& m : msg->markers)
          if (m.action == visualization_msgs::Marker::ADD)
            added.insert(m.ns);
        std::lock_guard<std::mutex> lock(marker_mutex);
        if (counting_markers)
          for (const std::string& ns : added)
            ++marker_counts[ns];
      }));

  ASSERT_TRUE(harness.waitFor([&] { return harness.haveJointState() && harness.haveState(); }, kStartupTimeout))
      << "no joint_states / avoidance_state: is the pipeline up?";

  // 1. Every nodelet in the one manager.
  const std::string list_service = manager + "/list";
  ASSERT_TRUE(ros::service::waitForService(list_service, ros::Duration(kStartupTimeout))) << list_service;
  nodelet::NodeletList list;
  ASSERT_TRUE(ros::service::call(list_service, list)) << list_service;
  std::set<std::string> loaded;
  for (const std::string& n : list.response.nodelets)
    loaded.insert(ros::names::resolve(n));
  for (const std::string& n : nodelets)
    EXPECT_EQ(loaded.count(ros::names::resolve(n)), 1u) << n << " is not loaded in " << manager;
  EXPECT_EQ(loaded.size(), nodelets.size()) << "the manager holds other nodelets than expected";

  // ... and the pipeline's topics come from the manager's process.
  const auto by_topic = topicPublishers();
  for (const Expected& e : topics)
  {
    if (e.topic == "tf")
      continue;  // robot_state_publisher
    const auto it = by_topic.find(ros::names::resolve(e.topic));
    ASSERT_NE(it, by_topic.end()) << e.topic << " has no publisher";
    EXPECT_EQ(it->second, std::set<std::string>{ros::names::resolve(manager)}) << e.topic;
  }

  // 2. A target, so that the motion control and the avoidance have something to show: the
  // hand ends at the edge of the opened task interval.
  const DemoCase demo = demoCase(kCase);
  const int effector = harness.effector(demo.effector);
  ASSERT_GE(effector, 0) << demo.effector;
  harness.publishTargetIn(effector, "feet", demo.target);
  EXPECT_TRUE(harness.waitFor(
      [&] {
        const TaskInterval interval = harness.interval(effector);
        return (interval.upper - interval.lower).maxCoeff() > 0.0;
      },
      kReachTimeout))
      << kCase << ": the task interval did not open";

  // 3. The rates over the window.
  for (auto& c : counters)
    c.second.start();
  {
    std::lock_guard<std::mutex> lock(marker_mutex);
    counting_markers = true;
  }
  const ros::WallTime begin = ros::WallTime::now();
  ros::WallDuration(kWindow).sleep();
  for (auto& c : counters)
    c.second.stop();
  {
    std::lock_guard<std::mutex> lock(marker_mutex);
    counting_markers = false;
  }
  const double window = (ros::WallTime::now() - begin).toSec();

  for (const Expected& e : topics)
  {
    const double rate = static_cast<double>(counters[e.topic].counted()) / window;
    std::printf("[ bringup ] %-16s %8.1f Hz (expected %.1f Hz)\n", e.topic.c_str(), rate, e.rate);
    EXPECT_GE(rate, kLowest * e.rate) << e.topic << ": too slow or dead";
    EXPECT_LE(rate, kHighest * e.rate) << e.topic << ": faster than designed";
    std::string property = e.topic + "_hz";
    std::replace(property.begin(), property.end(), '/', '_');  // an XML attribute name
    RecordProperty(property, std::to_string(rate));
  }
  // emergency_stop: latched, published at start-up and on changes only.
  EXPECT_GE(stop_counter.total(), 1) << names::kEmergencyStop << " (latched) never received";
  EXPECT_FALSE(harness.emergencyStop());

  // 4. The markers.
  std::lock_guard<std::mutex> lock(marker_mutex);
  for (const auto& m : marker_rates)
  {
    const double rate = static_cast<double>(marker_counts[m.first]) / window;
    std::printf("[ bringup ] %s markers (%s) %6.1f Hz (at most %.1f Hz)\n", names::kMarkers, m.first.c_str(), rate,
                m.second);
    EXPECT_GE(rate, kLowest * m.second) << "markers of namespace " << m.first << " missing or too rare";
    EXPECT_LE(rate, kHighest * m.second) << "markers of namespace " << m.first << " too frequent";
  }
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "bringup_test", 4);
}
