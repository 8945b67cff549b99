# graspd for noisy depth (structured-light sensors, the simulated camera of graspd-sim and
# graspd-mockrobot): bilateral smoothing before the analytic proposer's normals. It costs latency
# (docs/benchmarks.md), which is why it is not the default.
inference:
  analytic:
    smoothing_px: 5
