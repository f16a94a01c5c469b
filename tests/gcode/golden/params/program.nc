(numbered, named local and global parameters; a setting takes effect after its line)
G21 G90 G1 F100
#1 = 2 #2 = [#1 + 1]
G1 X#1 Y#2
#1 = [#1 * 3] G1 X#1
#<depth> = -1.5 #<_safe> = 5
G1 X#1 Y[#<depth> * 2] Z#<_safe>
#3 = 7
##3 = 4.25
G1 X#7 Y#<_x> Z[EXISTS[#<depth>] + EXISTS[#<nothing>]]
G1 X[#5220 + #<_metric> * 10] Y#5421 Z[#<_absolute> - #<_imperial>]
#4 = SIN[30]
G1 X[ATAN[1]/[1] MOD 40] Y[#4 ** 2 * 8] Z[FIX[-1.5] + FUP[1.2] + ROUND[0.5] + ABS[-1]]
G1 X[SQRT[16] + EXP[0] + LN[1]] Y[ACOS[0] - ASIN[1]] Z[TAN[45] + COS[0]]
G1 X[[1 EQ 1] + [1 NE 1] + [2 GT 1] + [2 GE 2] + [1 LT 2] + [1 LE 0]] Y[[1 AND 0] + [1 OR 0] + [1 XOR 1]] Z[2 ** 3 - 10 / 4]
M2
