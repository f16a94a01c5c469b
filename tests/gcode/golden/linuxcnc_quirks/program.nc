G20 F10
G80 G1 X1
G0 G80 Y1
G1 @1 ^90
G1 X2 G80
G2 I1
G1 X1.2.3
x3y3 ; lower case, no spaces
M2
