<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>parafoil_foxglove</name>
  <version>0.1.0</version>
  <description>Live view: every topic of the flight and a 3D scene (target, keep-out zones, canopy) served over Foxglove's WebSocket protocol (the only package that imports the Foxglove SDK).</description>
  <maintainer email="dev@parafoil-scp.invalid">parafoil-scp developers</maintainer>
  <license>Apache-2.0</license>

  <depend>parafoil_common</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rclpy</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>python3-foxglove-sdk</exec_depend>

  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
