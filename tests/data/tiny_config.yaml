# A tiny study for the workflow tests: every rule runs, in seconds.
near_far:
  eps: 0.1
learners: [random, euclidean, direct_global, covariance_local, kissme_global, kissme_local, lmnn_global, lmnn_local]
learner_params:
  random: {random_state: 0}
  euclidean: {}
  covariance_local: {reg: 0.1}
  kissme_global: {reg: 0.1}
  kissme_local: {reg: 0.1}
  lmnn_global: {mu: 0.5, margin: 1.0, max_iter: 20}
  lmnn_local: {mu: 0.5, margin: 1.0, max_iter: 20}
  direct_global: {margin: 1.0, max_iter: 20}
synthetic:
  seeds: [0, 1]
  n_primitives: 4
  dim: 3
  datasets:
    basic: {alpha: 2.0, noise_dims: 0, n_train: 60, n_test: 30, edge_fraction: 1.0}
    noisy: {alpha: 2.0, noise_dims: 2, n_train: 60, n_test: 30, edge_fraction: 1.0}
    edges20: {alpha: 2.0, noise_dims: 2, n_train: 60, n_test: 30, edge_fraction: 0.2}
  tables:
    table1_synthetic: [basic, noisy]
    table2_ablation: [noisy, edges20]
figure1:
  seed: 0
  n_primitives: 3
  alpha: 2.0
  noise_dims: 1
  n_train: 80
  n_test: 50
  grid: 16
  noise_value: 0.5
  learners: [euclidean, lmnn_global]
