(G41 / G42 with arcs meeting arcs: concave and convex arc-to-arc corners, arc-to-line and line-to-arc)
G20 G90 G17 F10
T1 M6
G0 X-0.5 Y0 Z0.1
G41
G1 X0 Y0
G2 X2 Y0 I1 J0
G2 X3 Y1 I1 J0
G3 X4 Y2 I0 J1
G3 X3 Y3 I-1 J0
G1 X1 Y3
G3 X0 Y2 I0 J-1
G1 X0 Y1
G40
G0 X-0.5 Y-0.5
G42
G1 X0 Y0
G3 X2 Y0 I1 J0
G3 X3 Y-1 I1 J0
G2 X4 Y-2 I0 J-1
G1 X5 Y-2
G2 X6 Y-1 I0 J1
G40
G0 X-1 Y-1
(an arc then a line turning into the tool's side: the arc is trimmed where the offsets meet)
G41
G1 X0 Y0
G3 X2 Y0 I1 J0
G1 X1 Y2
G2 X0 Y3 I-1 J0
G1 X-1 Y3
G40
G0 X-2 Y-2
M2
