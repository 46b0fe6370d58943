# pymoo's NSGA-II; pop_size x n_iter evaluations per call (the paper's budget: 100 x 10)
_target_: optimizers.nsga2.NSGA2
pop_size: 100
n_iter: 10
