perception:
  min_depth: 0.3
inference:
  proposer: analytic
service:
  max_in_flight: 4
