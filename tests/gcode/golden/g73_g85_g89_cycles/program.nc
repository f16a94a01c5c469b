(G73 chip-break peck, G85 and G89 bores, G98 / G99 mixed without G80, sticky words, L repeats; R and Z again after G80)
G20 G90 G17 F10
G0 X0 Y0 Z1
G98 G73 X1 Y1 Z-0.5 R0.1 Q0.2
X2
G99 G85 X3 Y1 Z-0.4 R0.1
G98 G89 X4 Y1 Z-0.3 R0.2 P0.5
G91 G99 G73 X0.5 Z-0.3 R-0.8 Q0.1 L2
G90 G99 G82 X6 Z-0.3 R0.05 P0.5
G83 X7 Y2 Z-0.35 R0.3 Q0.15
G80
G0 Z1
G81 X5
M2
