g3 1 1 0	# problem unknown
 4 4 1 1 1 	# vars, constraints, objectives, ranges, eqns
 3 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 4 4 4 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 14 4 	# nonzeros in Jacobian, obj. gradient
 2 4	# max name lengths: constraints, variables
 1 0 0 0 0	# common exprs: b,c,o,c1,o1
V4 0 0	#e
o0	#+
o2	#*
v0	#x[0]
v1	#x[1]
o41	#sin
v2	#x[2]
C0	#c1
o0	#+
o2	#*
v4	#e
v3	#x[3]
o16	#-
o5	#^
v0	#x[0]
n3
C1	#c2
o0	#+
o44	#exp
o0	#+
v0	#x[0]
o2	#*
n-1
v1	#x[1]
v4	#e
C2	#c4
o3	# /
o2	#*
v2	#x[2]
v3	#x[3]
o5	#^
o0	#+
v0	#x[0]
v1	#x[1]
n0.5
C3	#c3
n0
O0 1	#f
o54	# sumlist
21	# (n)
o5	#^
v4	#e
n2
o37	#tanh
v0	#x[0]
o38	#tan
v1	#x[1]
o39	#sqrt
v2	#x[2]
o40	#sinh
v3	#x[3]
o42	#log10
o0	#+
v0	#x[0]
n1
o43	#log
o0	#+
v1	#x[1]
n1
o2	#*
n0.1
o44	#exp
v2	#x[2]
o45	#cosh
v3	#x[3]
o46	#cos
v0	#x[0]
o47	#atanh
o0	#+
v1	#x[1]
n-0.5
o49	#atan
v2	#x[2]
o50	#asinh
v3	#x[3]
o51	#asin
o0	#+
v0	#x[0]
n-0.5
o53	#acos
o0	#+
v1	#x[1]
n-0.5
o52	#acosh
o0	#+
v2	#x[2]
n1.5
o15	# abs
o0	#+
v3	#x[3]
n-0.5
o5	#^
v0	#x[0]
v1	#x[1]
o5	#^
n2
v2	#x[2]
o3	# /
v3	#x[3]
o0	#+
v0	#x[0]
n1
o35	# if
o23	# le
n0.5
v0	#x[0]
o5	#^
v0	#x[0]
n2
o2	#*
n-1
v0	#x[0]
x4	# initial guess
0 0.2	#x[0]
1 0.35	#x[1]
2 0.5	#x[2]
3 0.6499999999999999	#x[3]
r	#4 ranges (rhs's)
0 0.1 2.0	#c1
4 1.5	#c2
2 -1	#c4
1 3	#c3
b	#4 bounds (on variables)
0 0.1 0.9	#x[0]
0 0.1 0.9	#x[1]
0 0.1 0.9	#x[2]
0 0.1 0.9	#x[3]
k3	#intermediate Jacobian column lengths
4
8
12
J0 4	#c1
0 0
1 2
2 0
3 0
J1 3	#c2
0 0
1 0
2 0
J2 4	#c4
0 0
1 0
2 0
3 0
J3 3	#c3
0 1
1 2
2 -1
G0 4	#f
0 0
1 3
2 0
3 0
