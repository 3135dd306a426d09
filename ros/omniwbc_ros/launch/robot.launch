<!-- The controller on a real RB-KAIROS+ (docs/ros.md): the base through Robotnik's
     interface, the arm through an effort group controller (ros_control's
     JointGroupEffortController takes std_msgs/Float64MultiArray on `command`). -->
<launch>
  <arg name="scenario" default="$(env OMNIWBC_SOURCE_DIR)/scenarios/thesis/whole_body.yaml"/>
  <arg name="variant" default=""/>
  <arg name="base_ns" default="/robot/robotnik_base_control"/>
  <arg name="arm_controller" default="/robot/arm/effort_joint_group_controller"/>
  <!-- franka_hw compensates gravity itself: the torques sent are tau - g(q). -->
  <arg name="subtract_gravity" default="true"/>
  <!-- true when joint_states' effort is the measured link-side torque with gravity (franka's tau_J), for the observer -->
  <arg name="measured_torque" default="false"/>
  <node pkg="omniwbc_ros" type="omniwbc_controller" name="omniwbc_controller" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="subtract_gravity" value="$(arg subtract_gravity)"/>
    <param name="measured_torque" value="$(arg measured_torque)"/>
    <remap from="odom" to="$(arg base_ns)/odom"/>
    <remap from="joint_states" to="/robot/joint_states"/>
    <remap from="omniwbc_controller/cmd_vel" to="$(arg base_ns)/cmd_vel"/>
    <remap from="omniwbc_controller/arm_effort_command" to="$(arg arm_controller)/command"/>
  </node>
</launch>
