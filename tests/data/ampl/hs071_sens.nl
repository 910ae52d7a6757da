g3 1 1 0	# problem unknown
 5 3 1 0 2 	# vars, constraints, objectives, ranges, eqns
 2 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 4 4 4 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 10 4 	# nonzeros in Jacobian, obj. gradient
 39 27	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
S4 1 sens_state_0
4 1
S4 1 sens_state_1
4 1
S4 1 sens_state_value_1
4 25.5
S5 1 sens_init_constr
2 1
S5 1 dcdp
2 1
S5 1 DeltaP
2 -0.5
C0	#_SENSITIVITY_TOOLBOX_DATA.constList[1]
o16	#-
o2	#*
o2	#*
o2	#*
v0	#x[0]
v1	#x[1]
v2	#x[2]
v3	#x[3]
C1	#_SENSITIVITY_TOOLBOX_DATA.constList[2]
o54	# sumlist
4	# (n)
o5	#^
v0	#x[0]
n2
o5	#^
v1	#x[1]
n2
o5	#^
v2	#x[2]
n2
o5	#^
v3	#x[3]
n2
C2	#_SENSITIVITY_TOOLBOX_DATA.paramConst[1]
n0
O0 0	#_SENSITIVITY_TOOLBOX_DATA.f
o2	#*
o2	#*
v0	#x[0]
v3	#x[3]
o54	# sumlist
3	# (n)
v0	#x[0]
v1	#x[1]
v2	#x[2]
x5	# initial guess
0 1.0	#x[0]
1 5.0	#x[1]
2 5.0	#x[2]
3 1.0	#x[3]
4 25.0	#_SENSITIVITY_TOOLBOX_DATA.p
r	#3 ranges (rhs's)
1 0	#_SENSITIVITY_TOOLBOX_DATA.constList[1]
4 40	#_SENSITIVITY_TOOLBOX_DATA.constList[2]
4 25.0	#_SENSITIVITY_TOOLBOX_DATA.paramConst[1]
b	#5 bounds (on variables)
0 1 5	#x[0]
0 1 5	#x[1]
0 1 5	#x[2]
0 1 5	#x[3]
3	#_SENSITIVITY_TOOLBOX_DATA.p
k4	#intermediate Jacobian column lengths
2
4
6
8
J0 5	#_SENSITIVITY_TOOLBOX_DATA.constList[1]
0 0
1 0
2 0
3 0
4 1
J1 4	#_SENSITIVITY_TOOLBOX_DATA.constList[2]
0 0
1 0
2 0
3 0
J2 1	#_SENSITIVITY_TOOLBOX_DATA.paramConst[1]
4 1
G0 4	#_SENSITIVITY_TOOLBOX_DATA.f
0 0
1 0
2 1
3 0
