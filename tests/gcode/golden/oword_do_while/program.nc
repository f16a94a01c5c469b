(do ... while runs its body at least once)
G21 G90 G1 F100
#1 = 0
o30 do
  #1 = [#1 + 1]
  G1 X#1
o30 while [#1 LT 3]
o31 do
  G1 Y5
o31 while [0]
M2
