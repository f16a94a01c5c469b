(an if that is false needs its endif: with none, the program is refused there, as LinuxCNC)
G21 G90 G1 F100
G1 X1
o50 if [0]
  G1 X2
M2
