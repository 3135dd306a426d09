# A goal for omniwbc_controller's ~trajectory (docs/ros.md): the task frame
# (the tool; V in base mode) from where the set point is now to this pose, on the
# library's PoseTrajectory (a line and a slerp on one time law) and its time-law
# scaling (the safety unit's speed_scaling slows it along the same path).
std_msgs/Header header               # frame: S (odom)
geometry_msgs/Pose pose              # the goal, in S
float64 duration                     # s; 0 = the shortest time the path limits allow
string law                           # trapezoid | quintic (empty: trapezoid)
