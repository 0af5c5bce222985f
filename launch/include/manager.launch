<launch>
  <!-- The one nodelet manager that holds the pipeline. -->
  <arg name="manager" default="sca_manager"/>
  <arg name="num_worker_threads" default="4"/>
  <arg name="realtime_priority" default="0"
       doc="0: normal scheduling; 1-99: the manager (every thread) runs SCHED_FIFO at this priority (chrt -f; needs root or an rtprio limit)"/>
  <arg name="rt_prefix" value="$(eval 'chrt -f ' + str(int(realtime_priority)) if 1 &lt;= int(realtime_priority) &lt;= 99 else ('' if int(realtime_priority) == 0 else _invalid_realtime_priority_must_be_0_to_99))"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"
        launch-prefix="$(arg rt_prefix)">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>
</launch>
