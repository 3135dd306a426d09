<!-- The simulated robot with the whole-body controller (docs/ros.md):
     roslaunch omniwbc_ros sim.launch [scenario:=FILE] [variant:=NAME] [rviz:=true] -->
<launch>
  <arg name="scenario" default="$(env OMNIWBC_SOURCE_DIR)/scenarios/thesis/whole_body.yaml"/>
  <arg name="variant" default=""/>
  <arg name="translational_stiffness" default="-1"/>
  <arg name="rotational_stiffness" default="-1"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="safety" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="engine" default="builtin"/>     <!-- builtin | mujoco (docs/ros.md) -->
  <arg name="lockstep" default="false"/>     <!-- one control cycle per sim step, the sim waiting for it -->
  <arg name="realtime_priority" default="0"/> <!-- > 0: the controller under SCHED_FIFO (needs root or CAP_SYS_NICE) -->
  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="omniwbc_ros" type="omniwbc_sim" name="omniwbc_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="engine" value="$(arg engine)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <remap from="arm_effort_command" to="omniwbc_controller/arm_effort_command"/>
    <remap from="cmd_vel" to="omniwbc_controller/cmd_vel"/>
  </node>
  <node pkg="omniwbc_ros" type="omniwbc_controller" name="omniwbc_controller" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="translational_stiffness" value="$(arg translational_stiffness)"/>
    <param name="rotational_stiffness" value="$(arg rotational_stiffness)"/>
    <param name="trigger" value="joint_states" if="$(arg lockstep)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <!-- The sim's joint_states effort is the torque its actuators applied: the observer's measured torques. -->
    <param name="measured_torque" value="true"/>
    <remap from="omniwbc_controller/speed_scaling" to="omniwbc_safety/speed_scaling" if="$(arg safety)"/>
    <remap from="omniwbc_controller/speed_limit" to="omniwbc_safety/speed_limit" if="$(arg safety)"/>
    <param name="speed_scaling_timeout" value="0.5" if="$(arg safety)"/>
  </node>
  <node pkg="omniwbc_ros" type="omniwbc_safety" name="omniwbc_safety" output="screen" if="$(arg safety)">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <remap from="controller_state" to="omniwbc_controller/state"/>
  </node>
  <!-- What rviz shows: the scenario's robot as URDF, rooted at the chassis (the sim's
       odom -> chassis TF places it), its links' TF from the joint states. -->
  <!-- The omniwbc CLI: next to the nodes in omniwbc's own build; in a catkin workspace
       pass cli:=/usr/local/bin/omniwbc (wherever omniwbc is installed). -->
  <arg name="cli" default="$(find omniwbc_ros)/bin/omniwbc"/>
  <arg name="omniwbc_cli" value="$(arg cli) export urdf --floating-base --scenario $(arg scenario)"/>
  <param name="robot_description" command="$(arg omniwbc_cli)" if="$(eval variant == '')"/>
  <param name="robot_description" command="$(arg omniwbc_cli) --variant $(arg variant)" unless="$(eval variant == '')"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <!-- 100 Hz, as the sim's odom -> chassis: a lookup between two samples of a
         moving arm interpolates over 10 ms (sim_tf measured 2 mm on the moving tool;
         1 kHz gives 0.1 mm but takes a quarter of a core here). -->
    <param name="publish_frequency" value="100"/>
  </node>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find omniwbc_ros)/rviz/omniwbc.rviz" if="$(arg rviz)"/>
</launch>
