# ROS camera calibration file (camera_calibration's fisheye output): equidistant.
image_width: 320
image_height: 240
camera_name: cam1
camera_matrix:
  rows: 3
  cols: 3
  data: [170.0, 0.0, 159.5, 0.0, 170.0, 119.5, 0.0, 0.0, 1.0]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [-0.02, 0.01, -0.004, 0.0005]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [170.0, 0.0, 159.5, 0.0, 0.0, 170.0, 119.5, 0.0, 0.0, 0.0, 1.0, 0.0]
