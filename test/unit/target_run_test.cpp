// The classification of one experiment target (reached, walked, interval, out of reach,
// failed) on synthetic motions whose class is known by construction.
#include <self_collision_avoidance/experiment/target_run.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/robot_config.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace self_collision_avoidance;

namespace
{
TargetRunConfig config()
{
  TargetRunConfig c;
  c.reach_tolerance = 1e-3;
  c.settle_speed = 1e-4;
  c.settle_window = 0.2;
  c.walk_distance = 0.01;
  c.time_limit = 10.0;
  c.observe_time = 0.5;
  c.interval_distance = 0.05;
  return c;
}

const Eigen::Vector3d kTarget(0.3, 0.2, 0.8);
const Eigen::Vector3d kStart(0.2, 0.25, 0.7);
constexpr double kDt = 0.001;

// Feeds samples at 1 kHz until the run finishes or `duration` passes; `make` fills one sample.
TargetRun run(const std::function<void(double, TargetRunSample&)>& make, double duration = 20.0,
              const TargetRunConfig& c = config(), NearestReachableDistance nearest = NearestReachableDistance())
{
  TargetRun r(c, kTarget, std::move(nearest));
  for (double t = 0.0; t < duration && !r.finished(); t += kDt)
  {
    TargetRunSample s;
    s.time = t;
    s.effector = kStart;
    s.base.setZero();
    s.min_distance = 0.08;
    s.zone = Zone::Warning;
    s.emergency_stop = false;
    s.avoidance_active = false;
    s.interval_active = false;
    make(t, s);
    r.add(s);
  }
  return r;
}

// First-order convergence from kStart to `end` with time constant tau.
Eigen::Vector3d approach(const Eigen::Vector3d& end, double t, double tau = 0.2)
{
  return end + (kStart - end) * std::exp(-t / tau);
}
}  // namespace

TEST(TargetRun, ConvergingToTheTargetIsReached)
{
  const TargetRun r = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Reached);
  EXPECT_LT(r.error(), 1e-3);
  EXPECT_GT(r.settleTime(), 1.0);  // exp(-t/0.2) * 0.17 m < 2e-5 m only after ~1.8 s
  EXPECT_FALSE(r.redZoneEntered());
  EXPECT_DOUBLE_EQ(r.minDistance(), 0.08);
}

TEST(TargetRun, ReachingAfterTheBaseMovedIsWalked)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    s.base = Eigen::Vector3d(0.3 * (1.0 - std::exp(-t / 0.2)), 0.0, 0.0);
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Walked);
  EXPECT_NEAR(r.walkedDistance(), 0.3, 1e-3);
}

TEST(TargetRun, SettlingAwayWithAvoidanceAndIntervalIsInterval)
{
  const Eigen::Vector3d edge = kTarget + Eigen::Vector3d(0.0, 0.04, 0.0);
  const TargetRun r = run([&edge](double t, TargetRunSample& s) {
    s.effector = approach(edge, t);
    s.avoidance_active = true;
    s.interval_active = true;
    s.zone = Zone::Yellow;
    s.min_distance = 0.03;
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Interval);
  EXPECT_NEAR(r.error(), 0.04, 1e-4);
}

// The nearest-reachable search for the tests of TargetRun: answers `distance` and counts the calls.
struct NearestStub
{
  double distance;
  int calls = 0;
  NearestReachableDistance callback()
  {
    return [this] {
      ++calls;
      return distance;
    };
  }
};

// Runs as run() does, with a nearest-reachable search.
TargetRun runWithSearch(const std::function<void(double, TargetRunSample&)>& make, NearestStub& nearest)
{
  return run(make, 20.0, config(), nearest.callback());
}

TEST(TargetRun, SettlingAwayWithoutAvoidanceAtTheNearestReachablePointIsOutOfReach)
{
  // Settles 0.3 m from the target; the search finds nothing more than 0.5 mm closer.
  const Eigen::Vector3d nearest_point = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  NearestStub nearest{0.3 - 5e-4};
  const TargetRun r = runWithSearch([&](double t, TargetRunSample& s) { s.effector = approach(nearest_point, t); },
                                    nearest);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::OutOfReach);
  EXPECT_EQ(nearest.calls, 1);  // asked once, when it settled
  EXPECT_DOUBLE_EQ(r.nearestReachable(), 0.3 - 5e-4);
}

TEST(TargetRun, SettlingAwayShortOfTheNearestReachablePointFails)
{
  // The search gets 2 mm closer than where the effector stopped: it stopped short for no reason.
  const Eigen::Vector3d nearest_point = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  NearestStub nearest{0.3 - 2e-3};
  const TargetRun r = runWithSearch([&](double t, TargetRunSample& s) { s.effector = approach(nearest_point, t); },
                                    nearest);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_NE(r.reason().find("further than the whole-body search reaches"), std::string::npos) << r.reason();
}

TEST(TargetRun, SettlingAwayWithoutASearchFails)
{
  const Eigen::Vector3d nearest_point = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  const TargetRun r = run([&](double t, TargetRunSample& s) { s.effector = approach(nearest_point, t); });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_TRUE(std::isnan(r.nearestReachable()));
}

namespace
{
// A hand the avoidance holds `short_by` (m) from the target, at the edge of an open interval.
std::function<void(double, TargetRunSample&)> heldBack(double short_by)
{
  const Eigen::Vector3d edge = kTarget + Eigen::Vector3d(0.0, short_by, 0.0);
  return [edge](double t, TargetRunSample& s) {
    s.effector = approach(edge, t);
    s.avoidance_active = true;
    s.interval_active = true;
  };
}
}  // namespace

TEST(TargetRun, TheSearchIsAskedOnceForEveryTargetNotReached)
{
  NearestStub nearest{0.0};
  const TargetRun reached = runWithSearch([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); },
                                          nearest);
  EXPECT_EQ(reached.outcome(), TargetOutcome::Reached);
  EXPECT_EQ(nearest.calls, 0);
  EXPECT_TRUE(std::isnan(reached.nearestReachable()));
  // An interval outcome is reported with the search's answer: was the target reachable?
  const TargetRun interval = runWithSearch(heldBack(0.04), nearest);
  EXPECT_EQ(interval.outcome(), TargetOutcome::Interval);
  EXPECT_EQ(nearest.calls, 1);
  EXPECT_DOUBLE_EQ(interval.nearestReachable(), 0.0);
}

// Fig. 5(b)'s equilibrium is within the walking threshold of the target: a hand the avoidance
// holds back further than that from a target the whole body reaches has failed.
TEST(TargetRun, HeldBackBeyondTheWalkingThresholdFails)
{
  NearestStub nearest{0.0};
  const TargetRun r = runWithSearch(heldBack(0.06), nearest);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_NE(r.reason().find("avoidance active"), std::string::npos) << r.reason();
}

// A robot that moves on after it seemed settled (a walk that starts late) had not settled: the
// run goes on and is classified when it settles for good; the joint speed while observed after
// that, and the yellow-zone entries of the whole run, are reported.
TEST(TargetRun, MovingOnAfterSettlingIsNotSettledAndObservationIsReported)
{
  const TargetRunConfig c = config();
  const Eigen::Vector3d short_of = kTarget + Eigen::Vector3d(0.0, 0.02, 0.0);
  const TargetRun r = run(
      [&](double t, TargetRunSample& s) {
        // Short of the target until 2.1 s (it seems settled from about 1.9 s), then walks to it;
        // in and out of the yellow zone twice.
        s.effector = t < 2.1 ? approach(short_of, t) : approach(kTarget, t - 2.1);
        s.base = Eigen::Vector3d(t < 2.1 ? 0.0 : 0.1 * (1.0 - std::exp(-(t - 2.1) / 0.2)), 0.0, 0.0);
        const bool yellow = (t > 0.5 && t < 0.6) || (t > 2.2 && t < 2.3);
        s.zone = yellow ? Zone::Yellow : Zone::Warning;
        s.joint_speed = t > 2.1 ? 0.004 : 0.0;
      },
      20.0, c);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Walked);
  EXPECT_GT(r.settleTime(), 2.1);
  EXPECT_EQ(r.yellowEntries(), 2);
  EXPECT_DOUBLE_EQ(r.settledJointSpeed(), 0.004);
}

TEST(TargetRun, DofsAtLimit)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf");
  Eigen::VectorXd q = 0.5 * (model.lowerLimits() + model.upperLimits());
  std::vector<int> all(static_cast<std::size_t>(model.dofCount()));
  for (int d = 0; d < model.dofCount(); ++d)
    all[static_cast<std::size_t>(d)] = d;
  EXPECT_TRUE(dofsAtLimit(model, q, all, 1e-3).empty());
  const int last = model.dofCount() - 1;
  q[last] = model.upperLimits()[last] - 5e-4;
  q[0] = model.lowerLimits()[0] + 2e-3;
  EXPECT_EQ(dofsAtLimit(model, q, all, 1e-3), std::vector<int>{ last });
  EXPECT_TRUE(dofsAtLimit(model, q, { 0 }, 1e-3).empty());
}

// nearestReachable on the shipped humanoid's left arm (l_wrist), the walking DOFs and the right
// arm held.
struct LeftArm
{
  KinematicModel model = KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf");
  int wrist = model.linkIndex("l_wrist");
  std::vector<int> dofs;  // the DOFs that move l_wrist, walking excepted
  Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
  Eigen::VectorXd middle = 0.5 * (lower.cwiseMax(-3.0) + upper.cwiseMin(3.0));
  ReachSearchConfig search{200, 1e-4};

  LeftArm()
  {
    for (int d = 0; d < model.dofCount(); ++d)
      if (model.dofMovesLink(d, wrist) && model.dofs()[static_cast<std::size_t>(d)].name.rfind("walk_", 0) != 0)
        dofs.push_back(d);
  }
  Eigen::Vector3d wristAt(const Eigen::VectorXd& q) const
  {
    KinematicState state = model.makeState();
    model.forwardKinematics(q, state);
    return state.link_poses[wrist].translation();
  }
  bool withinLimits(const Eigen::VectorXd& q) const
  {
    return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
  }
};

TEST(NearestReachable, FindsAReachableTargetFromANearbyPosture)
{
  LeftArm arm;
  ASSERT_GE(arm.dofs.size(), 5u);
  Eigen::VectorXd goal = arm.middle;
  const Eigen::Vector3d target = arm.wristAt(goal);
  Eigen::VectorXd start = goal;
  for (int d : arm.dofs)
    start[d] += 0.2;
  const ReachSearchResult r = nearestReachable(arm.model, arm.wrist, target, arm.dofs, {start}, arm.search);
  EXPECT_LT(r.distance, 1e-6);
  EXPECT_TRUE(arm.withinLimits(r.q));
  EXPECT_NEAR((arm.wristAt(r.q) - target).norm(), r.distance, 1e-12);
}

TEST(NearestReachable, StretchesANearlyStraightArmToItsLimit)
{
  // The creep the controller's fixed damping shows: the elbow 0.05 rad from straight (its upper
  // limit, 0), the target 0.4 m further out along the arm; the nearest point has the elbow at 0.
  LeftArm arm;
  const int elbow = arm.model.dofIndex("l_elbow");
  ASSERT_EQ(arm.upper[elbow], 0.0);
  Eigen::VectorXd start = arm.middle;
  start[elbow] = -0.05;
  KinematicState state = arm.model.makeState();
  arm.model.forwardKinematics(start, state);
  const Eigen::Vector3d elbow_point = state.link_poses[arm.model.linkIndex("l_forearm")].translation();
  const Eigen::Vector3d wrist = state.link_poses[arm.wrist].translation();
  const Eigen::Vector3d target = wrist + 0.4 * (wrist - elbow_point).normalized();
  const double before = (wrist - target).norm();
  const ReachSearchResult r = nearestReachable(arm.model, arm.wrist, target, arm.dofs, {start}, arm.search);
  // Straight to within 1 urad, where the reach lost is ~L theta^2 / 2 < 1e-12 m: straightening the
  // rest of the way gains nothing measurable.
  EXPECT_GT(r.q[elbow], -1e-6);
  Eigen::VectorXd straight = r.q;
  straight[elbow] = 0.0;
  EXPECT_LT(r.distance - (arm.wristAt(straight) - target).norm(), 1e-9);
  EXPECT_LT(r.distance, before - 1e-3);
  EXPECT_TRUE(arm.withinLimits(r.q));
}

TEST(NearestReachable, NoRandomPostureComesCloserToATargetOutOfReach)
{
  // 1.5 m above the head: out of reach. 20000 random postures within the limits (of the DOFs
  // searched) bound the true nearest distance from above; the search must do at least as well.
  LeftArm arm;
  const Eigen::Vector3d target = arm.wristAt(arm.middle) + Eigen::Vector3d(0.1, 0.3, 1.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double sampled = std::numeric_limits<double>::infinity();
  Eigen::VectorXd q = arm.middle;
  for (int i = 0; i < 20000; ++i)
  {
    for (int d : arm.dofs)
      q[d] = arm.lower[d] + unit(rng) * (arm.upper[d] - arm.lower[d]);
    sampled = std::min(sampled, (arm.wristAt(q) - target).norm());
  }
  const ReachSearchResult r = nearestReachable(arm.model, arm.wrist, target, arm.dofs, {arm.middle}, arm.search);
  EXPECT_LE(r.distance, sampled + 1e-9);
  EXPECT_GT(r.distance, 0.5);
  EXPECT_TRUE(arm.withinLimits(r.q));
}

TEST(NearestReachable, MovesOnlyTheGivenDofsAndTakesTheBestStart)
{
  LeftArm arm;
  const Eigen::VectorXd start = arm.middle;
  const Eigen::Vector3d target = arm.wristAt(start) + Eigen::Vector3d(0.0, 0.0, 2.0);  // out of reach
  const std::vector<int> only_elbow{arm.model.dofIndex("l_elbow")};
  const ReachSearchResult elbow = nearestReachable(arm.model, arm.wrist, target, only_elbow, {start}, arm.search);
  for (int d = 0; d < arm.model.dofCount(); ++d)
    if (d != only_elbow[0])
    {
      EXPECT_EQ(elbow.q[d], start[d]) << arm.model.dofs()[static_cast<std::size_t>(d)].name;
    }
  const ReachSearchResult all = nearestReachable(arm.model, arm.wrist, target, arm.dofs, {start}, arm.search);
  EXPECT_LT(all.distance, elbow.distance);
  // Two starts: the better end wins, whichever comes first.
  const ReachSearchResult both = nearestReachable(arm.model, arm.wrist, target, arm.dofs, {start, start}, arm.search);
  EXPECT_DOUBLE_EQ(both.distance, all.distance);
}

TEST(NearestReachable, ReadsTheShippedSearchAndRefusesBadEntries)
{
  const YAML::Node shipped = YAML::LoadFile(std::string(SCA_SOURCE_DIR) + "/config/experiment.yaml");
  const ReachSearchConfig c = parseReachSearchConfig(shipped["reach_search"], "reach_search");
  EXPECT_GT(c.iterations, 0);
  EXPECT_GT(c.damping, 0.0);
  for (const char* bad : {"{iterations: 0, damping: 1.0e-4}", "{iterations: 1.5, damping: 1.0e-4}",
                          "{iterations: 1.0e12, damping: 1.0e-4}",
                          "{iterations: 200, damping: -1}", "{iterations: 200}"})
  {
    try
    {
      parseReachSearchConfig(YAML::Load(bad), "reach_search");
      ADD_FAILURE() << bad << " accepted";
    }
    catch (const ConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find("reach_search."), std::string::npos) << e.what();
    }
  }
}

TEST(TargetRun, SettlingAwayWithAvoidanceButNoIntervalFails)
{
  const Eigen::Vector3d edge = kTarget + Eigen::Vector3d(0.0, 0.04, 0.0);
  const TargetRun r = run([&edge](double t, TargetRunSample& s) {
    s.effector = approach(edge, t);
    s.avoidance_active = true;
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
}

TEST(TargetRun, AnOscillationNeverSettlesAndFailsAtTheTimeLimit)
{
  // 1 mm amplitude at 5 Hz around the target: the error would pass as "reached" at times.
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = kTarget + Eigen::Vector3d(5e-4 * std::sin(2.0 * M_PI * 5.0 * t), 0.0, 0.0);
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "no settling within the time limit");
  EXPECT_TRUE(std::isnan(r.settleTime()));
}

TEST(TargetRun, AnEmergencyStopFails)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    if (t > 0.5)
    {
      s.emergency_stop = true;
      s.zone = Zone::Red;
      s.min_distance = 0.002;
    }
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "emergency stop");
  EXPECT_TRUE(r.redZoneEntered());
  EXPECT_DOUBLE_EQ(r.minDistance(), 0.002);
}

TEST(TargetRun, ANonFiniteValueFails)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    if (t > 0.3)
      s.effector.x() = std::numeric_limits<double>::quiet_NaN();
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "non-finite value");
}

TEST(TargetRun, NotFinishedWhileStillMoving)
{
  const TargetRun r = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); }, 0.5);
  EXPECT_FALSE(r.finished());
}

TEST(TargetRun, AbortFailsAnUnfinishedRunWithTheReasonAndKeepsAFinishedOne)
{
  TargetRun unfinished = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); }, 0.5);
  ASSERT_FALSE(unfinished.finished());
  unfinished.abort("never taken");
  EXPECT_TRUE(unfinished.finished());
  EXPECT_EQ(unfinished.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(unfinished.reason(), "never taken");

  TargetRun reached = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); });
  ASSERT_EQ(reached.outcome(), TargetOutcome::Reached);
  reached.abort("too late");
  EXPECT_EQ(reached.outcome(), TargetOutcome::Reached);
  EXPECT_TRUE(reached.reason().empty());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// The shipped section parses; a missing or bad entry is refused, naming it.
TEST(TargetRunConfigTest, ShippedParsesAndBadEntriesAreNamed)
{
  const YAML::Node shipped = loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/experiment.yaml")["target_run"];
  const TargetRunConfig c = parseTargetRunConfig(shipped, "target_run");
  EXPECT_GT(c.interval_distance, c.reach_tolerance);
  EXPECT_GT(c.time_limit, c.settle_window);
  for (const char* key : {"interval_distance", "observe_time", "reach_tolerance"})
  {
    YAML::Node missing = YAML::Clone(shipped);
    missing.remove(key);
    try
    {
      parseTargetRunConfig(missing, "target_run");
      ADD_FAILURE() << key << " missing was accepted";
    }
    catch (const ConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  YAML::Node negative = YAML::Clone(shipped);
  negative["observe_time"] = -1.0;
  EXPECT_THROW(parseTargetRunConfig(negative, "target_run"), ConfigError);
}
