%YAML:1.0
---
image_size: [ 752, 480 ]
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 462., 0., 371., 0., 461., 243., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.28, 0.09, 4.0e-04, -3.0e-04, 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 458., 0., 380., 0., 459., 236., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.27, 0.08, -2.0e-04, 5.0e-04, 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9992350107736894e-01, -3.0239151627159395e-03, -1.1993662087355611e-02, 2.9759158387121054e-03, 9.9998750017604066e-01, -4.0178870807868021e-03, 1.2005661918356569e-02, 3.9818875877839256e-03, 9.9992000112666024e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.2497, 0.0021, -0.0013 ]
