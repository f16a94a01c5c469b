(if / elseif / else / endif)
G21 G90 G1 F100
#1 = 2
o10 if [#1 EQ 1]
  G1 X1
o10 elseif [#1 EQ 2]
  G1 X2
o10 elseif [#1 EQ 2]
  G1 X22
o10 else
  G1 X3
o10 endif
o11 if [#1 GT 5]
  G1 Y1
o11 else
  G1 Y2
o11 endif
o12 if [#1 LT 5]
  o13 if [0]
    G1 Z1
  o13 endif
  G1 Z2
o12 endif
M2
