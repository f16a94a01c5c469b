(G10 L1 sets a tool's entry as given, L10 so the current position reads as given, L11 the same as if in G59.3)
G20 G90
G10 L2 P9 X1 Y2 Z3
G10 L2 P1 X0.5 Z0.25
G92 Z0.1
G0 X1 Y1 Z1
G10 L11 P1 X0.1 Z0.2
T1 M6
G43
G0 X0 Z0
G10 L10 P2 Z0.2
T2 M6
G43
G0 Z0
G10 L1 P3 Z0.75 R0.05
T3 M6
G43
G0 Z0
G49
G0 Z1
M2
