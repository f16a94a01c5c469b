(repeat / endrepeat, nested, with an incremental move)
G21 G90 G1 F100
o40 repeat [3]
  G91 G1 X1
  o41 repeat [2]
    G1 Y1
  o41 endrepeat
  G90
o40 endrepeat
o42 repeat [0]
  G1 Z9
o42 endrepeat
M2
