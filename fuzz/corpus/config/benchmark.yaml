# graspd as graspd-bench runs it through the service: the defaults, with rejected grasps
# published too (flagged collision_free: false), so that the benchmark can tell "no plan" (the
# planner rejected every proposal) from "no proposal".
planner:
  publish_colliding: true
