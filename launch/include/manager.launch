<launch>
  <!-- The one nodelet manager that holds the pipeline. -->
  <arg name="manager" default="sca_manager"/>
  <arg name="num_worker_threads" default="4"/>
  <arg name="realtime_priority" default="0"
       doc="0: normal scheduling; 1-99: the manager (every thread) runs SCHED_FIFO at this priority (chrt -f; needs root or an rtprio limit)"/>
  <arg name="cpu_affinity" default=""
       doc="empty: any CPU; a CPU list (taskset -c syntax, e.g. 1 or 2,3): the manager (every thread) runs on those CPUs only"/>
  <arg name="rt_prefix" value="$(eval 'chrt -f ' + str(int(realtime_priority)) if 1 &lt;= int(realtime_priority) &lt;= 99 else ('' if int(realtime_priority) == 0 else _invalid_realtime_priority_must_be_0_to_99))"/>
  <!-- Why pin: a message between nodelets is a hand-off between the manager's threads; on
       different CPUs each wake-up is an inter-processor interrupt, which a virtual machine makes
       expensive (docs/performance.md: the pinned runs of scripts/bench). -->
  <arg name="affinity_prefix" value="$(eval 'taskset -c ' + str(cpu_affinity) + ' ' if str(cpu_affinity).strip() else '')"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"
        launch-prefix="$(arg affinity_prefix)$(arg rt_prefix)">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>
</launch>
