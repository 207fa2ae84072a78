%YAML:1.0
---
image_width: 640
image_height: 480
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 550., 0., 320., 0., 550., 240., 0., 0., 1. ]
baseline: 1.2000000000000000e-01
P1: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 550., 0., 320., 0., 0., 550., 240., 0., 0., A., 1., 0. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 550., 0., 323., -66., 0., 550., 240., 0., 0., 0., 1., 0. ]
world_from_cam: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 1.0000000000000001e-01, 0., 1., 0.,
       -5.0000000000000000e-01, 0., 0., 1., 4.0000000000000002e-01, 0.,
       0., 0., 1. ]
table_plane: !!opencv-matrix
   rows: 1
   cols: +
   dt: d
   data: [ 0., -5.9999999999999998e-01, -8.0000000000000004e-01,
       5.0000000000000000e-01 ]
