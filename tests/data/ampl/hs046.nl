g3 1 1 0	# problem unknown
 5 2 1 0 2 	# vars, constraints, objectives, ranges, eqns
 2 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 4 5 4 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 6 5 	# nonzeros in Jacobian, obj. gradient
 2 4	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
C0	#c1
o0	#+
o2	#*
o5	#^
v0	#x[0]
n2
v2	#x[3]
o41	#sin
o0	#+
v2	#x[3]
o2	#*
n-1
v3	#x[4]
C1	#c2
o2	#*
o5	#^
v1	#x[2]
n4
o5	#^
v2	#x[3]
n2
O0 0	#f
o54	# sumlist
4	# (n)
o5	#^
o0	#+
v0	#x[0]
o2	#*
n-1
v4	#x[1]
n2
o5	#^
o0	#+
v1	#x[2]
n-1
n2
o5	#^
o0	#+
v2	#x[3]
n-1
n4
o5	#^
o0	#+
v3	#x[4]
n-1
n6
x5	# initial guess
0 0.7071067811865476	#x[0]
1 0.5	#x[2]
2 2.0	#x[3]
3 2.0	#x[4]
4 1.75	#x[1]
r	#2 ranges (rhs's)
4 1	#c1
4 2	#c2
b	#5 bounds (on variables)
3	#x[0]
3	#x[2]
3	#x[3]
3	#x[4]
3	#x[1]
k4	#intermediate Jacobian column lengths
1
2
4
5
J0 3	#c1
0 0
2 0
3 0
J1 3	#c2
1 0
2 0
4 1
G0 5	#f
0 0
1 0
2 0
3 0
4 0
