<?xml version="1.0"?>
<package format="2">
  <name>spencer_tracking_msgs</name>
  <version>1.0.9</version>
  <description>The two messages of the SPENCER people tracker that omniwbc_safety takes (TrackedPerson, TrackedPersons), with SPENCER's definitions: SPENCER is not packaged for Debian. Leave this package out of a workspace that holds SPENCER's own.</description>
  <maintainer email="omniwbc@example.org">omniwbc</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
