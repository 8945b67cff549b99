# graspd with its ROS 2 front end on (docs/ros2.md): `graspd --config deploy/ros2.yaml`.
# A RealSense-style camera driver on /camera/depth/*, the camera pose from TF, grasps in base_link.
ros2:
  enabled: true
  image_topic: /camera/depth/image_rect_raw
  camera_info_topic: /camera/depth/camera_info
  base_frame: base_link
