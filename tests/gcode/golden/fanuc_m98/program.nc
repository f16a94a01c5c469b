O0001 (main program number, as Fanuc posts write it)
G21 G90 G1 F100
M98 P1000 L2
G90 G1 X0 Y0
M98 P2000
M30
O1000 (incremental step, nested call)
G91 G1 X1
M98 P2000
M99
O2000
G91 G1 Y0.5
M99
