(M70 saves the modes, M72 restores them, M71 forgets them; M73 in a sub restores the caller's on return or endsub)
o<inch_steps> sub
  M73
  G20 G91 F5 S300
  G1 X0.1
  o1 if [#1 GT 0]
    o<inch_steps> return
  o1 endif
  G1 Y0.1
o<inch_steps> endsub
G21 G90 F200 S2500 M3
G0 X1 Y1
M70
G20 G91 F10 G55 M5 M8
G1 X1
M72
G1 X5 Y5
o<inch_steps> call [0]
G1 X10
o<inch_steps> call [1]
G1 Y10
M71
M72
M2
