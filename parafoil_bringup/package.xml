<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>parafoil_bringup</name>
  <version>0.1.0</version>
  <description>Composes the parafoil node set: closed loop, landing, Monte-Carlo campaigns, MCAP recording, replay, reports, launch file.</description>
  <maintainer email="dev@parafoil-scp.invalid">parafoil-scp developers</maintainer>
  <license>Apache-2.0</license>

  <depend>parafoil_common</depend>
  <depend>parafoil_control</depend>
  <depend>parafoil_guidance</depend>
  <depend>parafoil_sim</depend>
  <depend>ament_index_python</depend>
  <depend>rclpy</depend>
  <depend>rosgraph_msgs</depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
