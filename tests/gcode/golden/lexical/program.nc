%
(header comment)
g20g90f10 ; lower case, no spaces
  /G1 X9 (block delete: skipped)
g1x1y2(inline)z-0.1
G 1 X 2 . 5
N10 G1 X3
G1 X4 N20
G1 X(unclosed
G1 X((nested))
M2
%
