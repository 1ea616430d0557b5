# A dumped ROS 1 sensor_msgs/CameraInfo (rostopic echo) of an 800x600 sensor read out as a
# 640x480 window at (80, 60), binned 2x2: the frames are 320x240.
header:
  seq: 3
  stamp:
    secs: 1700000000
    nsecs: 0
  frame_id: cam3_optical_frame
height: 600
width: 800
distortion_model: plumb_bob
D: [-0.2, 0.04, 0.0005, 0.0, 0.0]
K: [400.0, 0.0, 401.0, 0.0, 400.0, 298.0, 0.0, 0.0, 1.0]
R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
P: [400.0, 0.0, 401.0, 0.0, 0.0, 400.0, 298.0, 0.0, 0.0, 0.0, 1.0, 0.0]
binning_x: 2
binning_y: 2
roi:
  x_offset: 80
  y_offset: 60
  height: 480
  width: 640
  do_rectify: true
