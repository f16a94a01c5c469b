(G41 / G42 around a pocket and a boss: entry moves, convex corners get arcs, concave corners are trimmed)
G20 G90 G17 F10
T1 M6
G0 X-0.5 Y-0.5 Z0.1
G41 D1
G1 X0 Y0
Y1
X1
G3 X2 Y1 I0.5 J0
G1 Y0
X0.5 Y0.25
X0
G40
G0 X-0.5 Y-0.5
G42.1 D0.25
G1 X0 Y0
X1
Y1
G2 X0 Y1 I-0.5 J0
G1 X0 Y0
G40
G0 X-1 Y0
(an arc as the entry move)
G41 D1
G2 X0 Y1 I1 J0
G1 X1
G40
G0 X-1 Y-1
M2
