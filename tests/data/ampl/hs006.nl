g3 1 1 0	# problem unknown
 2 1 1 0 1 	# vars, constraints, objectives, ranges, eqns
 1 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 1 1 1 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 2 1 	# nonzeros in Jacobian, obj. gradient
 1 2	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
C0	#c
o2	#*
n10
o16	#-
o5	#^
v0	#x1
n2
O0 0	#f
o5	#^
o0	#+
o2	#*
n-1
v0	#x1
n1
n2
x2	# initial guess
0 -1.2	#x1
1 1.0	#x2
r	#1 ranges (rhs's)
4 0	#c
b	#2 bounds (on variables)
3	#x1
3	#x2
k1	#intermediate Jacobian column lengths
1
J0 2	#c
0 0
1 10
G0 1	#f
0 0
