%YAML:1.0
---
# An example only: a 640x480 webcam with a 60-degree horizontal field of view and no
# distortion. Calibrate your own camera (OpenCV's calibration sample writes this format).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 554.3, 0., 319.5, 0., 554.3, 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
