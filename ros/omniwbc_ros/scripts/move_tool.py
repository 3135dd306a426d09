#!/usr/bin/python3
"""Sends the controller an equilibrium pose shifted from where the tool is now
(its orientation kept):  rosrun omniwbc_ros move_tool.py DX DY DZ"""
import copy
import sys

import rospy
from geometry_msgs.msg import PoseStamped


def main():
    rospy.init_node("move_tool", anonymous=True)
    d = [float(a) for a in sys.argv[1:4]] if len(sys.argv) >= 4 else [0.5, 0.0, 0.0]
    tool = rospy.wait_for_message("/omniwbc_sim/tool_pose", PoseStamped, timeout=30)
    goal = copy.deepcopy(tool)
    goal.header.frame_id = "odom"
    goal.pose.position.x += d[0]
    goal.pose.position.y += d[1]
    goal.pose.position.z += d[2]
    pub = rospy.Publisher("/omniwbc_controller/equilibrium_pose", PoseStamped, queue_size=1, latch=True)
    rospy.sleep(0.5)
    pub.publish(goal)
    rospy.sleep(0.5)
    print("equilibrium pose sent: %.3f %.3f %.3f" % (goal.pose.position.x, goal.pose.position.y, goal.pose.position.z))


if __name__ == "__main__":
    main()
