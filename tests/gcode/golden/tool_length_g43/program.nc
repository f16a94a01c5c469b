(tool length offsets: G43 with and without H, G43.1, G43.2, G49; a tool not in the table)
G20 G90 G17 F10
T1 M6
G43
G0 X1 Y1 Z0.5
G1 Z0
T2 M6 G43 H2
G0 Z0.5
G43.1 Z0.25
G1 Z0
G43.2 H1
G1 Z-0.1
G49
G0 Z1
T3 M6
G43 H3
G0 X2 Z0
T7
M2
