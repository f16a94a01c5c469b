(while / endwhile with break and continue)
G21 G90 G1 F100
#1 = 0
o20 while [#1 LT 10]
  #1 = [#1 + 1]
  o21 if [#1 MOD 2 EQ 0]
    o20 continue
  o21 endif
  o22 if [#1 GT 7]
    o20 break
  o22 endif
  G1 X#1
o20 endwhile
G1 Y#1
o23 while [0]
  G1 Z99
o23 endwhile
M2
