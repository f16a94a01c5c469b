(cutter compensation entry moves exactly one tool radius long: LinuxCNC accepts them; shorter ones it refuses)
G20 F10
T1 M6
G0 X0.0625 Y0
G41 G0 X0 Y0
G1 Y1
G40 G0 X-1
G0 X0.0624 Y4
G41 G0 X0 Y4
M2
