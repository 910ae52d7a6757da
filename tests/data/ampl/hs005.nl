g3 1 1 0	# problem unknown
 2 0 1 0 0 	# vars, constraints, objectives, ranges, eqns
 0 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 0 2 0 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 0 2 	# nonzeros in Jacobian, obj. gradient
 1 2	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
O0 0	#f
o0	#+
o0	#+
o41	#sin
o0	#+
v0	#x1
v1	#x2
o5	#^
o0	#+
v0	#x1
o2	#*
n-1
v1	#x2
n2
n1
x2	# initial guess
0 0.0	#x1
1 0.0	#x2
r	#0 ranges (rhs's)
b	#2 bounds (on variables)
0 -1.5 4	#x1
0 -3 3	#x2
k1	#intermediate Jacobian column lengths
0
G0 2	#f
0 -1.5
1 2.5
