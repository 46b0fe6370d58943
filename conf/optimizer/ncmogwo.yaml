# NCMOGWOA (Peng et al. 2024): MOGWO with the constraint penalty of eq. 41-43. Defaults: Tables 1 and 4.
# pop_size x (n_iter + 1) evaluations per call (initial pack + one pack per iteration)
_target_: optimizers.ncmogwo.NCMOGWO
pop_size: 100       # wolves (Table 1, M_P)
n_iter: 10          # iterations T (Table 1, T_P)
archive_size: 50    # archive capacity (Table 4)
n_grid: 30          # grid cells per objective, the two unbounded end cells included (Table 1, N_grid)
alpha: 0.1          # grid inflation per side, fraction of the archive's range (Table 1, eq. 35's alpha)
beta: 4.0           # leader selection pressure, weight n_c^-beta (Table 1)
gamma: 2.0          # deletion pressure, weight n_c^gamma (Table 1)
penalty: 1000.0     # p_f, penalty per unit of inequality violation (Table 1; p_g has no equality constraints to act on)
