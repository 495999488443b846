<?xml version="1.0"?>
<!-- ackermann_msgs rebuilt from its two message definitions (no wheel of it exists); the
     message names, fields and DDS type names are those of ros-drivers/ackermann_msgs 2.x. -->
<package format="3">
  <name>ackermann_msgs</name>
  <version>2.0.2</version>
  <description>Ackermann steering messages, as f1tenth_gym_ros and the F1TENTH stack use them</description>
  <maintainer email="f1exp@example.com">f1exp</maintainer>
  <license>BSD</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
