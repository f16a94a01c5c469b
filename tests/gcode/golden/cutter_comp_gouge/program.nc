(a slot narrower than the tool: the inside corner cannot be reached without gouging)
G20 G90 G17 F10
G0 X-1 Y0 Z0.1
G41.1 D0.5
G1 X0 Y0
X2
Y0.1
X0
G40
M2
