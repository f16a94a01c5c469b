(sub with arguments, a return value, named locals per call level, #1-#30 restored)
G21 G90 G1 F100
o<square> sub
  #<half> = [#1 / 2]
  G1 X[#2 - #<half>] Y[#3 - #<half>]
  G1 X[#2 + #<half>]
  G1 Y[#3 + #<half>]
  G1 X[#2 - #<half>]
  G1 Y[#3 - #<half>]
  #5 = 99
o<square> endsub [#1 * 4]
o200 sub
  o<square> call [#1] [#2] [#2]
  o200 return [#<_value> + 1]
  G1 X1000
o200 endsub
#<half> = 7
#5 = 3
o<square> call [4] [10] [20]
G1 X#<_value> Y#<half> Z#5
o200 call [2] [30]
G1 X#<_value> Y#<_value_returned> Z#1
M2
