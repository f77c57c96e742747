<!-- The grid SLAM mapper, beside a running simulator or a played bag:
       roslaunch drl_nav mapping.launch
     It subscribes /scan, /velodyne_points and tf odom -> base_link, and
     publishes /map, /map_metadata, tf map -> odom, ~gain and the OctoMap's
     projection. Parameters: config/mapper.yaml. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security)"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="octomap" default="true" doc="also build the 3D OctoMap from /velodyne_points"/>
  <arg name="rviz" default="false" doc="rviz with rviz/mapping.rviz"/>
  <arg name="map_publish_interval" default="1.0" doc="s of sim time between /map messages"/>
  <node pkg="drl_nav" type="mapper_node" name="mapper" output="screen" required="true">
    <rosparam command="load" file="$(find drl_nav)/config/mapper.yaml"/>
    <param name="octomap/enabled" value="$(arg octomap)"/>
    <param name="map_publish_interval" value="$(arg map_publish_interval)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz_mapping" args="-d $(find drl_nav)/rviz/mapping.rviz"/>
</launch>
