<launch>
  <!-- The one nodelet manager that holds the pipeline, at real-time scheduling and on one CPU
       where the system allows it (scripts/realtime_exec says once what to set where it does
       not, and starts the manager anyway). -->
  <arg name="manager" default="sca_manager"/>
  <arg name="num_worker_threads" default="2"/>
  <arg name="realtime_priority" default="$(optenv SCA_REALTIME_PRIORITY 50)"
       doc="0: normal scheduling; 1-99: the manager (every thread) runs SCHED_FIFO at this priority (needs root or an rtprio limit; refused: a warning and normal scheduling)"/>
  <arg name="cpu_affinity" default="$(optenv SCA_CPU_AFFINITY auto)"
       doc="auto: the last CPU (when there are several) if the manager runs at SCHED_FIFO, else any CPU; empty: any CPU; a CPU list (taskset -c syntax, e.g. 1 or 2,3): the manager (every thread) runs on those CPUs only"/>
  <!-- Why pin: a message between nodelets is a hand-off between the manager's threads; on
       different CPUs each wake-up is an inter-processor interrupt, which a virtual machine makes
       expensive (docs/performance.md). -->
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"
        launch-prefix="$(find self_collision_avoidance)/scripts/realtime_exec --priority '$(arg realtime_priority)' --cpus '$(arg cpu_affinity)' --">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>
</launch>
