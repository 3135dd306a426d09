<!-- The simulated robot with the whole-body controller (docs/ros.md):
     roslaunch omniwbc_ros sim.launch [scenario:=FILE] [variant:=NAME] -->
<launch>
  <arg name="scenario" default="$(env OMNIWBC_SOURCE_DIR)/scenarios/thesis/whole_body.yaml"/>
  <arg name="variant" default=""/>
  <arg name="translational_stiffness" default="-1"/>
  <arg name="rotational_stiffness" default="-1"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="safety" default="true"/>
  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="omniwbc_ros" type="omniwbc_sim" name="omniwbc_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <remap from="arm_effort_command" to="omniwbc_controller/arm_effort_command"/>
    <remap from="cmd_vel" to="omniwbc_controller/cmd_vel"/>
  </node>
  <node pkg="omniwbc_ros" type="omniwbc_controller" name="omniwbc_controller" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="translational_stiffness" value="$(arg translational_stiffness)"/>
    <param name="rotational_stiffness" value="$(arg rotational_stiffness)"/>
    <remap from="omniwbc_controller/speed_scaling" to="omniwbc_safety/speed_scaling" if="$(arg safety)"/>
  </node>
  <node pkg="omniwbc_ros" type="omniwbc_safety" name="omniwbc_safety" output="screen" if="$(arg safety)">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <remap from="controller_state" to="omniwbc_controller/state"/>
  </node>
</launch>
