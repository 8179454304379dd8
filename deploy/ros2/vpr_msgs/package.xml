<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vpr_msgs</name>
  <version>1.0.0</version>
  <description>
    Message definitions of the vpr place-recognition services (vpr-extractor, vpr-matcher), wire
    version 1. Their names and layouts equal the IDL the services are built from (idl/vpr_msgs/msg in
    the vpr repository; tests/idl/wire_definitions_test.cc checks it field by field), so a ROS 2 node
    can publish requests to vpr-matcher and read its answers with no bridge, and `ros2 topic echo`
    shows every vpr topic.
  </description>
  <maintainer email="vpr@example.org">vpr maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
