# The state of the omniwbc whole-body impedance controller, one per cycle
# published (docs/ros.md). Frames as in the thesis: S (odom), E (tool), D (desired).
std_msgs/Header header
string mode                         # base | arm | whole (the controlled bodies)
bool blending                       # a mode switch is blending the two laws' commands
geometry_msgs/Pose tool_pose        # ^S T_E of the task frame (E; V in base mode), measured
geometry_msgs/Pose desired_pose     # ^S T_D
float64[6] desired_twist            # the set point's nominal twist [v; omega] in S (before the speed scaling)
float64[3] base_reference_rate      # the base rates in S the posture reference asks for at the nominal set point (NaN: the posture does not follow the task)
float64[6] pose_error               # x-tilde = [^D p_ed; 2 eps_ed] (eq. 3.5), m and rad
float64[6] pose_error_rate          # x-tilde-dot (eq. 3.6)
float64[] tau                       # commanded arm torques, N m (one per arm joint)
float64[3] base_velocity            # commanded base twist in V: v_x, v_y (m/s), omega_z (rad/s)
float64[36] stiffness               # K in D axes, row-major (N/m, N m/rad)
float64[36] damping                 # D_d of this cycle in D axes, row-major
uint32 limits                       # LimitFlag bits that clipped (docs/control.md)
bool safe_output                    # the safe output replaced the law this cycle
string status                       # the library's Status ("ok", "non-finite value", ...)
string fault                        # the stage that failed, or why the safe output ("stale odometry", ...)
float64 speed_scaling               # the time-law scaling in use (from the safety node), 1 = nominal
float64 speed_limit                 # the hard cap on the time-law rate (from the safety node), 1 = none
float64 time_rate                   # the path clock's rate now (0: stopped on the path)
bool trajectory_active              # a path is being followed
uint64 cycles                       # control cycles run
uint64 missed_cycles                # control periods with no cycle (the node fell behind); cycles + missed_cycles = periods elapsed
time input_stamp                    # header.stamp of the last joint state the law used
float64 cycle_time                  # s, wall time of this cycle: its start (timer or joint state) to the commands handed to the publish thread
# After the contact (docs/ros.md, "Collision detection"; the scenario's controller.observer):
float64[6] external_wrench          # the observer's estimate at the task frame, [force; moment] in S (N, N m)
bool external_wrench_valid          # the observer runs in this mode and the estimate is valid
bool collision                      # a collision was detected (latched until ~clear_collision)
string collision_joint              # the joint whose link it was isolated to ("" if none; the base's yaw coordinate, e.g. base_yaw, for the chassis)
float64 collision_ratio             # max_i |r_i| / threshold_i this cycle (>= 1: out of the band)
bool expected_interaction           # ~expected_interaction: no detection while true
string reaction                     # the reaction since the detection: "" (none detected), none, stop, reflex, retract
