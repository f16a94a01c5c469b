(canned cycles in a turned coordinate system: hole positions and G91 steps turn with it, R and Z do not)
G21 G17 G98 F100
G10 L2 P1 X10 Y5 R30
G54
G0 X0 Y0 Z5
G81 X10 Y0 R2 Z-3
X20 Y10
G91 G81 X5 Y0 R-1 Z-2 L3
G90 G80 G99
G83 X0 Y10 R2 Z-6 Q2
G80
M2
