# Ray: a cluster started with `ray start --head --node-ip-address=127.0.0.1 --port=6390` (or any address).
# Needs its own environment: pip install -e '.[ray]' (hydra-ray-launcher pins cloudpickle < 3).
#   python -m harness hydra/launcher=ray_local hydra.launcher.ray.init.address=127.0.0.1:6390 -m 'seed=range(100)'
defaults:
  - ray

ray:
  init:
    address: 127.0.0.1:6390
    include_dashboard: false
    object_store_memory: null   # the launcher's default is for a local instance; a running cluster refuses it
    _node_ip_address: 127.0.0.1 # with RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0 the driver stays on loopback
  remote:
    num_cpus: 1
