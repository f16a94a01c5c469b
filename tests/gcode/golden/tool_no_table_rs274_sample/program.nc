(no tool table: T1-T3 are rs274's standalone sample tools, with W012 once each; T4 is not a tool)
G20 G90 G17 F10
T1 M6
G43
G0 X1 Y1 Z0.5
G1 Z0
T3 M6 G43 H3
G0 Z0.5
G41 D2
G1 X2 Y1
G1 X2 Y2
G40
G1 X3 Y3
G49
G0 Z1
T4
M2
