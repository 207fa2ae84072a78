%YAML:1.0
---
image_width: 640
image_height: 4802000000000000000e-01
P1: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 550., 0., 320., 0., 0., 550., 240., 0., 0., 0., 1,. 0. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 550., 0., 323., -66., 0., 550., 420., 0., 0., 0., 1., 0. ]
