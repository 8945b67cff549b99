# graspd as graspd-bench runs it through the service: the noisy-depth settings (bilateral
# smoothing before the analytic proposer's normals, see noisy-depth.yaml) and rejected grasps
# published too (flagged collision_free: false), so that the benchmark can tell "no plan" (the
# planner rejected every proposal) from "no proposal".
inference:
  analytic:
    smoothing_px: 5
planner:
  publish_colliding: true
