%YAML:1.0
---
# Intrinsics of a 64x48 colour camera and a 32x24 depth camera.
rgb:
   width: 64
   height: 48
   fx: 52.5
   fy: 52.5
   cx: 31.5
   cy: 23.5
   distortion: [ 0.1, -0.05, 0., 0., 0.01 ]
depth:
   width: 32
   height: 24
   fx: 26.0
   fy: 26.0
   cx: 15.5
   cy: 11.5
   scale: 5000.
T_rgb_depth: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0.025, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]
T_camera_imu: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., -1., 0., 0.01, 0., 0., -1., 0.002, 1., 0., 0., -0.005, 0., 0., 0., 1. ]
