# A dumped ROS 2 sensor_msgs/CameraInfo (ros2 topic echo): rational_polynomial, as RGB-D
# sensors publish.
header:
  stamp:
    sec: 1700000000
    nanosec: 0
  frame_id: cam0_optical_frame
height: 240
width: 320
distortion_model: rational_polynomial
d: [0.42, -0.9, 0.0008, -0.0005, 0.35, 0.55, -0.55, 0.25]
k: [200.0, 0.0, 161.2, 0.0, 201.0, 118.4, 0.0, 0.0, 1.0]
r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
p: [200.0, 0.0, 161.2, 0.0, 0.0, 201.0, 118.4, 0.0, 0.0, 0.0, 1.0, 0.0]
binning_x: 0
binning_y: 0
roi:
  x_offset: 0
  y_offset: 0
  height: 0
  width: 0
  do_rectify: false
