// Test node of latency_probe.test: waits for the reports of the two probes and checks that they
// measured (finite, non-negative latencies from every topic; the probe in the manager with
// ~stage_topics, so joint_states and self_distance too) and that the zero-copy evidence
// discriminates: every message the probe inside the manager received is the published object,
// none that the probe in its own process received is. No timing assertions.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace
{
YAML::Node waitForReport(const std::string& probe)
{
  ros::NodeHandle nh;
  std::string text;
  ros::Subscriber sub = nh.subscribe<std_msgs::String>(
      probe + "/report", 1, [&text](const std_msgs::String::ConstPtr& m) { text = m->data; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90.0);
  while (ros::ok() && text.empty() && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  if (text.empty())
    ADD_FAILURE() << "no report from " << probe;
  return text.empty() ? YAML::Node() : YAML::Load(text);
}

void expectMeasured(const YAML::Node& report, const char* topic)
{
  SCOPED_TRACE(topic);
  const YAML::Node t = report[topic];
  ASSERT_TRUE(t.IsMap());
  EXPECT_GT(t["received"].as<long>(), 0);
  for (const char* key : { "p50", "p99", "max" })
  {
    const double value = t["latency_us"][key].as<double>();
    EXPECT_TRUE(std::isfinite(value)) << key;
    EXPECT_GE(value, 0.0) << key;
  }
  EXPECT_LE(t["latency_us"]["p50"].as<double>(), t["latency_us"]["p99"].as<double>());
  EXPECT_LE(t["latency_us"]["p99"].as<double>(), t["latency_us"]["max"].as<double>());
}
}  // namespace

TEST(LatencyProbe, InsideTheManagerSeesZeroCopy)
{
  const YAML::Node report = waitForReport("probe_in_manager");
  ASSERT_TRUE(report.IsMap());
  for (const char* topic : { "self_distance", "joint_center", "joint_command" })
  {
    expectMeasured(report, topic);
    EXPECT_EQ(report[topic]["zero_copy"].as<long>(), report[topic]["received"].as<long>()) << topic;
  }
  expectMeasured(report, "joint_states");
  EXPECT_GE(report["joint_states"]["missed_steps"].as<long>(), 0);
  EXPECT_GE(report["joint_command"]["deadline_missed"].as<long>(), 0);
  EXPECT_GE(report["joint_command"]["stalls"].as<long>(), 0);
  EXPECT_LE(report["joint_command"]["deadline_missed_in_stalls"].as<long>(),
            report["joint_command"]["deadline_missed"].as<long>());
  EXPECT_GT(report["joint_command"]["control_periods"].as<double>(), 0.0);
  const double cpu = report["cpu"]["pct_of_one_core"].as<double>();
  EXPECT_TRUE(std::isfinite(cpu));
  EXPECT_GT(cpu, 0.0);
  ASSERT_EQ(report["cpu"]["pids"].size(), 1u);
  // bringup.launch cpu_affinity:=0 (latency_probe.test): every thread of the manager on CPU 0.
  const std::string task_dir = "/proc/" + report["cpu"]["pids"][0].as<std::string>() + "/task";
  int threads = 0;
  for (const auto& task : std::filesystem::directory_iterator(task_dir))
  {
    std::ifstream status(task.path() / "status");
    std::string line, allowed;
    while (std::getline(status, line))
      if (line.rfind("Cpus_allowed_list:", 0) == 0)
        allowed = line.substr(line.find(':') + 1);
    allowed.erase(0, allowed.find_first_not_of(" \t"));
    EXPECT_EQ(allowed, "0") << task.path();
    ++threads;
  }
  EXPECT_GT(threads, 1) << "the manager's threads (" << task_dir << ")";
}

TEST(LatencyProbe, OutsideTheManagerSeesCopies)
{
  const YAML::Node report = waitForReport("probe_outside");
  ASSERT_TRUE(report.IsMap());
  EXPECT_FALSE(report["self_distance"]) << "stage topics measured without ~stage_topics";
  for (const char* topic : { "joint_center", "joint_command" })
  {
    expectMeasured(report, topic);
    EXPECT_EQ(report[topic]["zero_copy"].as<long>(), 0) << topic;
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "latency_probe_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
