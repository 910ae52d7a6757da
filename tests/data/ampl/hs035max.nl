g3 1 1 0	# problem unknown
 3 1 1 0 0 	# vars, constraints, objectives, ranges, eqns
 0 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 0 3 0 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 3 3 	# nonzeros in Jacobian, obj. gradient
 1 4	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
C0	#c
n0
O0 1	#f
o0	#+
o16	#-
o54	# sumlist
5	# (n)
o2	#*
n2
o5	#^
v0	#x[0]
n2
o2	#*
n2
o5	#^
v1	#x[1]
n2
o5	#^
v2	#x[2]
n2
o2	#*
o2	#*
n2
v0	#x[0]
v1	#x[1]
o2	#*
o2	#*
n2
v0	#x[0]
v2	#x[2]
n-9
x3	# initial guess
0 0.5	#x[0]
1 0.5	#x[1]
2 0.5	#x[2]
r	#1 ranges (rhs's)
2 -3	#c
b	#3 bounds (on variables)
2 0	#x[0]
2 0	#x[1]
2 0	#x[2]
k2	#intermediate Jacobian column lengths
1
2
J0 3	#c
0 -1
1 -1
2 -2
G0 3	#f
0 8
1 6
2 4
