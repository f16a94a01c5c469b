
%
(program)
G20 G90 F10
G1 X1 Y0.5
G1 X0
%
(trailer comment only)

