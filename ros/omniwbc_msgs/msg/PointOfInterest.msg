# A point of the robot the Safe Motion Unit watches (docs/safety.md), for the
# ~check service of omniwbc_safety.
string name
string link                          # the link (body) it is fixed to
geometry_msgs/Point point            # in the link's frame, m
geometry_msgs/Vector3 direction      # the most harmful direction u, in the link's frame (unit after normalising)
bool along_motion                    # u = the direction of the point's own velocity instead
string primitive                     # sphere | edge | wedge | flat | any (empty: sphere)
string region                        # ISO/TS 15066 body region (empty: chest)
float64 size                         # m, sphere or edge radius (documentation)
