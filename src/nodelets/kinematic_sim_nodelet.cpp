// KinematicSimNodelet: the robot without hardware. A thin adapter over KinematicSim
// (include/self_collision_avoidance/kinematic_sim.h): integrates joint_command and publishes
// joint_states at simulation.rate; robot_state_publisher turns them into tf, including the base
// pose (the walking DOFs are joints below the world-fixed root frame odom).
//
// Subscribes: joint_command (sensor_msgs/JointState, positions by name; velocities are not
// used), emergency_stop (std_msgs/Bool, latched: true holds every joint).
// Publishes: joint_states (sensor_msgs/JointState: position and velocity of every DOF, model
// order).
// Parameters: robot_description, sca_config (robot YAML, section simulation); private
// ~initial_posture ({joint: position}, default the rest posture of the robot YAML) and
// ~control_rate (Hz, overrides simulation.rate; bringup.launch passes the same value to the
// motion control).
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematic_sim.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <boost/function.hpp>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>

#include <memory>
#include <mutex>
#include <string>

namespace self_collision_avoidance
{
class KinematicSimNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg);
  void timerCallback(const ros::TimerEvent& event);

  std::shared_ptr<const KinematicModel> model_;
  ros::Publisher joint_states_pub_;
  ros::Subscriber command_sub_;
  ros::Subscriber emergency_stop_sub_;
  ros::Timer timer_;

  std::unique_ptr<JointNameMap> command_map_;  // used by the command callback only
  Eigen::VectorXd command_q_;

  std::mutex mutex_;  // guards the simulator
  std::unique_ptr<KinematicSim> sim_;
  SimStatus last_status_ = SimStatus::NoCommand;
};

void KinematicSimNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  KinematicSimConfig config;
  try
  {
    LoadedRobot robot = loadRobot(nh);
    model_ = robot.model;
    const YAML::Node& root = robot.yaml;
    config = parseKinematicSimConfig(root["simulation"], names::kConfigParam + std::string(".simulation"));
    readRateOverride(pnh, names::kControlRateParam, config.rate);
    Eigen::VectorXd initial = robot.config.rest_posture;
    XmlRpc::XmlRpcValue posture;
    if (pnh.getParam("initial_posture", posture))
      initial = parsePosture(toYaml(posture), *model_, initial, pnh.resolveName("initial_posture"));
    sim_ = std::make_unique<KinematicSim>(model_, config, initial);
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("KinematicSimNodelet: %s", e.what());
    throw;
  }
  command_map_ = std::make_unique<JointNameMap>(*model_);
  command_q_ = sim_->positions();

  joint_states_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointStates, 1);
  command_sub_ = nh.subscribe<sensor_msgs::JointState>(
      names::kJointCommand, 1,
      boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
          [this](const sensor_msgs::JointState::ConstPtr& m) { commandCallback(m); }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  emergency_stop_sub_ = nh.subscribe<std_msgs::Bool>(
      names::kEmergencyStop, 1,
      boost::function<void(const std_msgs::Bool::ConstPtr&)>(
          [this](const std_msgs::Bool::ConstPtr& m) { emergencyStopCallback(m); }));
  timer_ = nh.createTimer(ros::Duration(1.0 / config.rate), [this](const ros::TimerEvent& ev) { timerCallback(ev); });
  NODELET_INFO("KinematicSimNodelet: %d DOF at %.0f Hz, command timeout %.3f s", model_->dofCount(), config.rate,
               config.command_timeout);
}

void KinematicSimNodelet::commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  std::string error;
  if (!command_map_->read(msg->name, msg->position, command_q_, error))
  {
    NODELET_ERROR_THROTTLE(1.0, "%s refused: %s (the joints keep the previous command)", names::kJointCommand,
                           error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!sim_->setCommand(command_q_, ros::Time::now().toSec(), error))
    NODELET_ERROR_THROTTLE(1.0, "%s refused: %s", names::kJointCommand, error.c_str());
}

void KinematicSimNodelet::emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  sim_->setEmergencyStop(msg->data);
}

void KinematicSimNodelet::timerCallback(const ros::TimerEvent&)
{
  const ros::Time now = ros::Time::now();
  sensor_msgs::JointStatePtr msg(new sensor_msgs::JointState);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_->step(now.toSec());
    const SimStatus status = sim_->status();
    if (status != last_status_)
    {
      if (status == SimStatus::CommandTimedOut)
        NODELET_WARN("%s: no command for longer than %.3f s: the joints hold", names::kJointCommand,
                     sim_->config().command_timeout);
      else if (status == SimStatus::EmergencyStop)
        NODELET_WARN("emergency stop: the joints hold");
      else if (status == SimStatus::Following)
        NODELET_INFO("following %s", names::kJointCommand);
      last_status_ = status;
    }
    toJointStateMsg(*model_, sim_->positions(), sim_->velocities(), *msg);
  }
  msg->header.stamp = now;
  joint_states_pub_.publish(sensor_msgs::JointStateConstPtr(msg));
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::KinematicSimNodelet, nodelet::Nodelet)
