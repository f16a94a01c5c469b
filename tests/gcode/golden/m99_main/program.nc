(M99 in the main program ends it, as LinuxCNC's rs274)
G21 G90 G1 F100
G1 X1
M99
G1 X2
