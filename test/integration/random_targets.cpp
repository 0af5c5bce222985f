// rostest of the paper's experiment (Section V: ">100 randomly generated arm targets ... no
// cases of red zone violation or targets that could not be reached"). Runs
// sca_experiment (the engine of scripts/random_targets) against the pipeline of
// random_targets.test and checks its final line and every row of its CSV:
//   - zero red-zone entries, zero failures;
//   - every target is reached, walked to, held off at its task interval (inside the yellow
//     zone), or out of reach: settled at the nearest reachable point, i.e. the search of
//     nearestReachable (target_run.h) from the settled posture got the hand no more than
//     reach_tolerance (config/experiment.yaml) closer; nothing else may stop the hand short;
//   - and no out_of_reach target is a local minimum of the controller: the second search, from
//     the rest posture with the base where it settled, must not get the hand reach_tolerance
//     closer at a posture outside the yellow zone (the robot reaches every target outside the
//     yellow zone that its joint limits allow; docs/method.md, the joint limit avoidance).
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
int g_n = 120;
int g_seed = 1;

std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line)
  {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
    {
      fields.push_back(field);
      field.clear();
    }
    else
      field += c;
  }
  fields.push_back(field);
  return fields;
}

TEST(RandomTargets, NoRedZoneNoFailureEveryReachableTargetReached)
{
  char csv_template[] = "/tmp/random_targets_rostest.XXXXXX";
  const int fd = mkstemp(csv_template);
  ASSERT_GE(fd, 0);
  close(fd);
  const std::string csv = csv_template;
  const std::string command = "rosrun self_collision_avoidance sca_experiment __name:=sca_experiment --n " +
                              std::to_string(g_n) + " --seed " + std::to_string(g_seed) + " --csv " + csv +
                              " --label avoidance=true";
  std::printf("running: %s\n", command.c_str());
  std::fflush(stdout);
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string last;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe))
  {
    std::fputs(buffer, stdout);
    std::fflush(stdout);
    last = buffer;
  }
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "sca_experiment exit status " << status << "; its last line: " << last;

  // Every row first: CI's summary shows the first few failures, and a row names the target and
  // why it failed.
  std::ifstream in(csv);
  ASSERT_TRUE(in.good()) << csv;
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i)
    column[header[i]] = i;
  const double reach_tolerance =
      self_collision_avoidance::parseTargetRunConfig(
          self_collision_avoidance::loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/experiment.yaml")["target_run"],
          "target_run")
          .reach_tolerance;
  for (const char* name : { "name", "outcome", "reason", "red_zone", "min_distance_m", "error_m", "nearest_reachable_m",
                            "reachable" })
    ASSERT_TRUE(column.count(name)) << "CSV has no column " << name;
  int rows = 0;
  while (std::getline(in, line))
  {
    if (line.empty())
      continue;
    ++rows;
    const std::vector<std::string> f = splitCsv(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    const std::string& name = f[column["name"]];
    const std::string& outcome = f[column["outcome"]];
    EXPECT_NE(outcome, "failed") << name << ": " << f[column["reason"]];
    EXPECT_EQ(f[column["red_zone"]], "0") << name << " entered the red zone";
    if (outcome == "out_of_reach")
    {
      // The proof that it is out of reach, as the CSV reports it: the whole-body search gets no
      // closer (and so the target is not reachable).
      const double error = std::stod(f[column["error_m"]]);
      const double nearest = std::stod(f[column["nearest_reachable_m"]]);
      EXPECT_LT(error - nearest, reach_tolerance)
          << name << ": out of reach " << 1e3 * (error - nearest) << " mm short of the nearest reachable point";
      EXPECT_GE(nearest, reach_tolerance) << name << ": the search reaches it";
      EXPECT_EQ(f[column["reachable"]], "0") << name;
    }
    // Every target the whole-body search can reach is reached (the paper's Section V).
    if (f[column["reachable"]] == "1")
    {
      EXPECT_TRUE(outcome == "reached" || outcome == "walked") << name << ": reachable but " << outcome;
    }
  }
  EXPECT_EQ(rows, g_n);

  // The final line, in sca_experiment's summary format.
  int targets = -1, reached = -1, walked = -1, interval = -1, out_of_reach = -1, failed = -1, red = -1;
  double min_distance_mm = -1.0;
  const int fields = std::sscanf(last.c_str(),
                                 "targets: %d reached: %d walked: %d interval: %d out_of_reach: %d failed: %d "
                                 "red_zone_entries: %d min_distance_mm: %lf",
                                 &targets, &reached, &walked, &interval, &out_of_reach, &failed, &red,
                                 &min_distance_mm);
  ASSERT_EQ(fields, 8) << "last line: " << last;
  EXPECT_EQ(targets, g_n);
  EXPECT_EQ(reached + walked + interval + out_of_reach + failed, targets);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(red, 0);
  // The box covers the arm's reach and beyond: both direct reaching and walking must occur.
  EXPECT_GT(reached, 0);
  EXPECT_GT(walked, 0);
  std::remove(csv.c_str());
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "random_targets_rostest");
  ros::NodeHandle pnh("~");
  pnh.param("n", g_n, g_n);
  pnh.param("seed", g_seed, g_seed);
  return RUN_ALL_TESTS();
}
