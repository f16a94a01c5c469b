G20 F10
M30
(comment after the end: no warning)
G1 X1
G1 X2
