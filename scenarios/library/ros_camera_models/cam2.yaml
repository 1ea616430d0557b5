# ROS camera calibration file of a camera whose rectified stream (image_rect) the frames are:
# P differs from K, and R turns the rectified view by 3 degrees about the optical y axis.
image_width: 320
image_height: 240
camera_name: cam2
camera_matrix:
  rows: 3
  cols: 3
  data: [200.0, 0.0, 159.5, 0.0, 200.0, 119.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.25, 0.06, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [0.998629534755, 0.0, -0.052335956243, 0.0, 1.0, 0.0, 0.052335956243, 0.0, 0.998629534755]
projection_matrix:
  rows: 3
  cols: 4
  data: [185.0, 0.0, 157.0, 0.0, 0.0, 185.0, 121.0, 0.0, 0.0, 0.0, 1.0, 0.0]
