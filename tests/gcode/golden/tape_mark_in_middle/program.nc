%
(Fusion MPCNC post start code)
G20 G90
% vfd enable
G0 X1 Y1
G1 Z-0.1 F10
G1 X2
M30
%
