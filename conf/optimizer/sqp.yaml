# Multi-objective SQP baseline: scalarised SLSQP (scipy) subproblems from random starts.
# Evaluations vary per call (every finite-difference row counted); about 600 per call on the 3-variable step problem
_target_: optimizers.sqp.SQP
n_points: 50              # subproblems, one per slot of Table 4's archive of 50
n_iter: 10                # SLSQP iteration limit per subproblem (Table 4's iterations)
tol: 1.0e-06              # SLSQP ftol on the scaled objective
fd_step: 1.4901161193847656e-08   # forward-difference step in the unit box (sqrt of machine epsilon)
scalarization: epsilon    # epsilon (epsilon-constraint sweep) | weighted_sum
augmentation: 0.01        # weight on every scaled objective in every subproblem (augmented epsilon-constraint)
