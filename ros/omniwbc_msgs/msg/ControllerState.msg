# The state of the omniwbc whole-body impedance controller, one per cycle
# published (docs/ros.md). Frames as in the thesis: S (odom), E (tool), D (desired).
std_msgs/Header header
string mode                         # base | arm | whole
geometry_msgs/Pose tool_pose        # ^S T_E, measured
geometry_msgs/Pose desired_pose     # ^S T_D
float64[6] desired_twist            # the set point's nominal twist [v; omega] in S (before the speed scaling)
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
