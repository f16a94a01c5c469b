(G5 cubic splines, one mirroring the previous control point, and a G5.1 quadratic one, as LinuxCNC)
G21 G17 G90 F100
G0 X0 Y0
G5 I0 J3 P0 Q-3 X1 Y1
G5 P0 Q-3 X2 Y2
G5.1 X4 Y0 I1 J-1
G91 G5.1 X2 Y2 I2 J0
G90 G1 X10 Y0
M2
