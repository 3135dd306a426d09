# The state of the omniwbc Safe Motion Unit node, one per evaluation (docs/ros.md):
# Algorithm 1 on the controller's nominal twist, and per POI the speed the robot
# reached (from the measured joint states and odometry), in S (odom).
std_msgs/Header header
float64 scaling                      # s in [0, 1] sent on ~speed_scaling (0: bad input, stop)
float64 speed_limit                  # the hard cap sent on ~speed_limit: s while a person is within a limiting POI's threshold, else 1
string status                        # the library's Status of the evaluation
int32 limiting_poi                   # index of the most conservative active POI, -1 if none
bool protective_stop                 # the measured speeds exceed the curves with the clock already slowed: s = 0 (docs/safety.md)
uint32 persons                       # how many people were taken (fresh ones only)
string[] poi_names
float64[] reflected_mass             # kg, along u (eq. 2.83)
float64[] v_safe                     # m/s from the POI's safety curve (-1: none)
float64[] v_desired                  # m/s along u at the nominal (unscaled) twist
float64[] v_achieved                 # m/s along u of the measured state: |u . J_poi q-dot|
float64[] distance                   # m to the nearest person, in the plane (-1: nobody)
bool[] active                        # within threshold + look-ahead (with hysteresis)
bool[] within_threshold              # within the threshold: the limit is hard there
geometry_msgs/Point[] position       # of each POI, in S
geometry_msgs/Vector3[] velocity     # measured velocity of each POI, in S
geometry_msgs/Vector3[] direction    # u, unit, in S
