(G93 inverse time: each feed move takes 1/F minutes; G95: F per spindle revolution; G94 per minute; a change zeroes F)
G21 G90 G17 F100
G1 X10
G94 F150
G1 X20
G93
G1 X30 F2
G2 X40 Y0 I5 F0.5
G0 X0
G1 Y10 Z-1 F4
G94 F250
G1 X5
S1000 M3
G95 F0.1
G1 X15
S500
G1 X25
G94
G1 X30
M2
