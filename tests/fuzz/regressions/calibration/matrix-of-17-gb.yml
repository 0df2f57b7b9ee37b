%YAML:1.0
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 811., 0., 3.1950000000000000e+02, 0., 811.,
       2.3950000000000000e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 811., 1., 3.1950000000000000e+02, 0., 811.,
       2.3950000000000000e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows:‰3
   cols: 1
   dt: d
   data: [ -1.2000000000000000e-01, 0., 0. ]
Q: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ !., 0., 0., -3.1950000000000000e+02, 0., 1., 0.,
       -2.3950000000000000e+02, 0., 0., 0., 811., 0., 0.,
       8.3333333333333339e+00, 0. ]
