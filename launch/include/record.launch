<launch>
  <!-- A bag of every topic of the pipeline (the obstacle sets, not the point cloud's heavy
       obstacle_cloud), into record_dir/sca_<date-time>.bag (scripts/plot_bag
       turns it into plots). Included by bringup.launch (record:=true); the plot test starts it
       alone next to a running pipeline and stops it when its motion is done. -->
  <arg name="record_dir" default="$(env HOME)/.ros"/>
  <node pkg="rosbag" type="record" name="sca_record" output="screen"
        args="-o $(arg record_dir)/sca --regex '/(joint_states|joint_command|self_distance|joint_center|task_intervals|emergency_stop|avoidance_state|walk_request|obstacles|tf|tf_static|sca/markers|.*/target|.*/clear_target)'"/>
</launch>
