(o<name> call finds name.ngc beside the program when the profile's subroutine_path has no match)
G21 G90 G1 F100
o<bump> call [3]
G1 X#<_value>
M2
