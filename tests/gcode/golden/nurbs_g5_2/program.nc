(G5.2 ... G5.3 NURBS: LinuxCNC's example, weights and order, a second curve from where the first ended)
G21 G17 G90
G0 X0 Y0
F100
G5.2 P1 L3
     X0 Y1 P1
     X2 Y2 P1
     X2 Y0 P1
     X0 Y0 P2
G5.3
G1 X5 Y0
G5.2 X5 Y3 P3 L4
     X8 Y4 P1
     X9 Y1 P0.5
     X12 Y0 P1
     X14 Y2 P1
G5.3
G1 X15
M2
