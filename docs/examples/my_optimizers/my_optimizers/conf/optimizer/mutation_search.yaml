_target_: my_optimizers.MutationSearch
pop_size: 50
n_iter: 20
sigma: 0.1
