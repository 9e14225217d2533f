%YAML:1.0
---
# Pepper's bottom (mouth) camera at 640x480: a real calibration (docs/architecture.md, "Pepper facts"),
# in the format OpenCV's calibration tool writes. The simulator renders with
# these intrinsics and this plumb-bob distortion.
camera_name: CameraBottom
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 617.42, 0., 323.59, 0., 615.75, 248.27, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.102, -0.274, -0.0007, 0.0012, 0. ]
