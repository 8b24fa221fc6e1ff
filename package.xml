<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>stewart_ros</name>
  <version>0.1.0</version>
  <description>
    ROS 2 nodes for parallel manipulators (Gough-Stewart hexapods of general 6-6 and 6-3
    geometry, and the 3-PRS mechanism): inverse kinematics with limit checks, forward
    kinematics over all assembly modes with branch tracking, and inverse dynamics.
  </description>
  <maintainer email="maintainers@stewart-ros.dev">stewart_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every package the code imports; test/test_docs.py checks this list against the
       imports of stewart_ros/ and launch/. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <!-- fk_node's TF broadcast; imported optionally (not in the Jazzy wheels on PyPI). -->
  <exec_depend>tf2_ros</exec_depend>
  <!-- The launch file (launch/stewart.launch.py). -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- The demo's and stewart workspace's plots, and the workspace's progress bar. -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- ruckig: the Python module of the pip package "ruckig" (>= 0.19, setup.py installs it).
       No rosdep key provides it: the key "ruckig" resolves to the ROS release of the C++
       library, built without its Python module, so install it with pip. -->
  <exec_depend>ruckig</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>builtin_interfaces</test_depend>
  <test_depend>lifecycle_msgs</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
