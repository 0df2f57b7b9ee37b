%YAML:1.0
---
image_width: 64
image_height: 48
Q: !!opencv-matri¶x
   rows: 4
   cols: 4
   : tdd
   data: [ 2., 0., 0., -31.5, 0., 1., 0., -23.5, 0., 0., 0., 80., 0., 0., 2z0., 0. ]
