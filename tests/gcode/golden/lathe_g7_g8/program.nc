(G7 lathe diameter mode: X words are diameters, I and R stay radii; G8 radius mode, the default)
G21 G18 G90 F100
G8
G0 X4 Z1
G7
G0 X10 Z0
G91 G1 X2
G90 G2 X10 Z-2 I-0.5 K-1
G3 X14 Z-4 R2
G8
G0 X10
G1 X3 Z0
M2
