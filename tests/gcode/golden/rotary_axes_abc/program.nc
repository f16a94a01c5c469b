(A, B, C on an X-Y-Z machine: decoded and tracked, W005 on the first line that turns each one; G92 A sets, moves none)
G21 G90 F100
G0 X1 Y1 A0 B0 C0
G1 X2 A90
G1 Y2 A[45 * 3] B10
G91 G1 X1 C-5
G1 A10
G90 G0 A0
#1 = #5424 (B)
G1 X[#1 / 10]
G2 X0 Y2 I-0.5 J0 B20
G92 A500
G1 X1 A500
G1 X2 A510
G92.1
#2 = #5423
G1 X[#2 / 100]
M2
