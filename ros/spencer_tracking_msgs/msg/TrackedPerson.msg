# One person followed by the SPENCER people tracker (spencer_people_tracking,
# package spencer_tracking_msgs, release 1.0.x). The fields, their types and
# their order are SPENCER's, so that the message's MD5 sum is the same and the
# tracker's topic connects unchanged (docs/ros.md, omniwbc_safety).
uint64 track_id       # the same for the same person over time
bool is_occluded      # the person is not observed now (the track is predicted)
bool is_matched       # a detection was associated with the track this cycle
uint64 detection_id   # that detection (meaningless while occluded)
duration age          # since the track began

# From the tracker's filter state and covariance; a variance above 99999 on
# the diagonal marks a component (z, the orientation, the angular rates) as unset.
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
