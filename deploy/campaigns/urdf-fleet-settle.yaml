# Tuning sweep of urdf-fleet-delay25 (issue 18, item 4): the heavy joints' K_t (PUMA joints 1-3,
# Panda joints 1-4, every agent alike) against Gamma^-1 on the gravity parameters. The paper's
# delays and eq. 25 stay as shipped. Results: docs/robots.md, "A mixed fleet in 3-D".
scenario: ../scenarios/urdf-fleet-delay25.yaml
vary:
  zip:
    - agents.0.controller.Kt: ["[5, 5, 2, 0.02, 0.02, 0.02]", "[25, 25, 10, 0.02, 0.02, 0.02]", "[50, 50, 20, 0.02, 0.02, 0.02]"]
      agents.2.controller.Kt: ["[5, 5, 2, 0.02, 0.02, 0.02]", "[25, 25, 10, 0.02, 0.02, 0.02]", "[50, 50, 20, 0.02, 0.02, 0.02]"]
      agents.1.controller.Kt: ["[5, 5, 5, 5, 1, 1, 0.5]", "[25, 25, 25, 25, 1, 1, 0.5]", "[50, 50, 50, 50, 2, 2, 0.5]"]
      agents.3.controller.Kt: ["[5, 5, 5, 5, 1, 1, 0.5]", "[25, 25, 25, 25, 1, 1, 0.5]", "[50, 50, 50, 50, 2, 2, 0.5]"]
  controller.gamma_inv.gravity: [0.001, 0.01]
metrics:
  - sync_settle_time
  - max(pairs.sync_error_max_after_10s)
  - max(agents.tracking_error_final)
  - max(agents.tracking_error_max_after_10s)
