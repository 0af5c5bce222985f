<launch>
  <!-- The one nodelet manager that holds the pipeline. -->
  <arg name="manager" default="sca_manager"/>
  <arg name="num_worker_threads" default="4"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>
</launch>
