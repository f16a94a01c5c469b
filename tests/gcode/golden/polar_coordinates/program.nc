(polar coordinates: @ distance, ^ angle in degrees about the program origin; in G91 added to the current point's)
G21 G17 F100
G0 @10 ^90
G1 @5 ^0
G1 ^90
G1 @8
G0 X1 Y1
G91 G0 @1 ^90
G0 ^-45
G90 G10 L2 P1 X5 Y5
G1 @2 ^30 Z-1
G2 @2 ^120 I-1.7321 J-1
G1 @3 X1
M2
