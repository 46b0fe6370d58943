# Bearing-only tracking of a constant-velocity target with a biased sensor (docs/bearing_tracking.md): the closed
# loop of problem=bearing_only with a moving target. Units: degrees (angles; turn rates in deg/s), metres, seconds.
_target_: problems.bearing_tracking.episode.BearingTrackingProblem

# --- episode and UAV (as problem=bearing_only) ---
duration: 100.0          # s
dt: 0.1                  # s; sampling and control interval
theta0: 30.0             # deg; initial heading
uav_x0: 20.0             # m
uav_y0: 20.0

# --- the target: constant velocity with white-noise acceleration (docs/bearing_tracking.md, "Target motion") ---
target_x: 500.0          # m; position at t = 0
target_y: 500.0
target_vx: 3.0           # m/s; velocity at t = 0 (4.2 m/s, across the first line of sight)
target_vy: -3.0
accel_psd: 0.01          # m^2/s^3; power spectral density of the acceleration, per axis (1 m/s of velocity drift in 100 s)

# --- measurement ---
bias: 3.0                # deg; true, constant bearing bias
noise_std: 1.0           # deg

# --- EKF on [x, y, v_x, v_y, b] (docs/bearing_tracking.md, "Estimator") ---
x0: random               # random: the first estimate drawn per seed from N(truth, P0) (the PCRB is then a bound) | fixed
estimate_x0: 470.0       # m; the first estimate when x0 = fixed
estimate_y0: 470.0
estimate_vx0: 0.0        # m/s
estimate_vy0: 0.0
bias0: 0.0               # deg
p0_pos_std: 25.0         # m
p0_vel_std: 5.0          # m/s
p0_bias_std: 5.729577951308232   # deg (0.1 rad, as the stationary loop's default prior); 0: the bias known
q_bias_std: 0.0          # deg per step; the filter's bias random walk (the true bias is constant)
filter_accel_psd: null   # m^2/s^3; null: accel_psd (a matched filter)
planner_target: measured # measured: p_U + R_hat [cos(h - b_hat), sin(h - b_hat)] with v_hat | estimate | truth (oracle)

# --- per-step problem and choice (as problem=bearing_only) ---
v_min: 5.0               # m/s
v_max: 30.0
omega_min: -15.0         # deg/s
omega_max: 15.0
delta: null              # 1/s; null = optimized in [delta_min, delta_max]
delta_min: 0.01
delta_max: 0.2
r_safe: 50.0             # m
r_switch: 300.0          # m
selection: two_stage     # two_stage | tcm | min_f1
topsis: minmax           # vector | minmax
integrator: exact        # exact | euler
horizon: 50              # steps the step problem predicts, holding the control (and the target's velocity)
budget: 1100             # evaluations per control step for every optimizer; null: each optimizer's own
rank_rtol: 4.440892098500626e-16  # numerical rank tolerance relative to s_max
