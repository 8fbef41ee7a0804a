<!-- cbostm_node on a robot: roslaunch cbostm.launch site:=/path/site.yaml [points:=/camera/depth/points]
     Topics and parameters: docs/ros.md. -->
<launch>
  <arg name="site" />
  <arg name="templates" default="" />
  <arg name="map" default="$(env HOME)/.ros/cbostm/map.db" />
  <arg name="world_frame" default="" />  <!-- empty: the site file's world_frame (default map) -->
  <arg name="robot" default="" />
  <arg name="points" default="/camera/depth/points" />
  <arg name="depth_image" default="/camera/depth/image_raw" />
  <arg name="compressed_depth" default="/camera/depth/image_raw/compressedDepth" />
  <arg name="camera_info" default="/camera/depth/camera_info" />
  <arg name="utc_offset_minutes" default="0" />
  <arg name="tf_cache" default="30" />
  <arg name="queue_size" default="2" />
  <arg name="reload_period" default="2" />
  <arg name="publish" default="" />  <!-- the fleet's broker, mqtt://HOST:PORT (needs robot); empty: none -->

  <node pkg="cbostm" type="cbostm_node" name="cbostm" output="screen" respawn="true" respawn_delay="2">
    <param name="site" value="$(arg site)" />
    <param name="templates" value="$(arg templates)" />
    <param name="map" value="$(arg map)" />
    <param name="world_frame" value="$(arg world_frame)" />
    <param name="robot" value="$(arg robot)" />
    <param name="utc_offset_minutes" value="$(arg utc_offset_minutes)" />
    <param name="tf_cache" value="$(arg tf_cache)" />
    <param name="queue_size" value="$(arg queue_size)" />
    <param name="reload_period" value="$(arg reload_period)" />
    <param name="publish" value="$(arg publish)" />
    <remap from="points" to="$(arg points)" />
    <remap from="depth/image" to="$(arg depth_image)" />
    <remap from="depth/compressed" to="$(arg compressed_depth)" />
    <remap from="depth/camera_info" to="$(arg camera_info)" />
  </node>
</launch>
