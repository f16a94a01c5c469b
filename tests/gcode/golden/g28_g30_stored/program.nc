(G28 and G30 to the stored positions of the .var file; G28.1 / G30.1 store; G91 G28)
G20 G90 G17 F10
G0 X3 Y3 Z3
G28 Z2
G28
G30 X4
G0 X1 Y0.5
G28.1
G0 X0 Y0 Z0
G28
G91 G28 X0.25
G90 G30.1
G30
M2
