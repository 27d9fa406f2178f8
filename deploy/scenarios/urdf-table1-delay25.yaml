# paper-sim-delay25 with Table I's arms loaded from URDF (deploy/robots/table1-agent{1..4}.urdf)
# and the generic serial-chain regressor, Theta = 10 standard inertial parameters per link instead
# of the planar lumped D, G. Theta_hat(0) = 0.8 Theta keeps its physical meaning, so the first
# torque is the same; after that the run differs from paper-sim-delay25 by construction: the
# lumped law's D_ab and G_b adapt independently, while standard parameters keep D_ab = l_a G_b
# (rank P = 2n), so no Gamma^-1 here can reproduce it (docs/robots.md, "Cross-check against
# Table I"). urdf-table1-lumped-delay25 is the same plant with the lumped regressor: that one
# agrees with paper-sim-delay25 to rounding.
extends: paper-sim-delay25.yaml
name: urdf-table1-delay25
description: paper-sim-delay25 with the Table I arms as URDF and the generic regressor.
# CHOICE: Gamma^-1 = 0.001 on every standard parameter. m and m c (the "gravity" kind) also
# enter M(q), so their columns of Y carry the reference accelerations that make the paper's
# gravity gain of 1.0 diverge within 0.02 s (agent 2 at t = 0.019 s).
controller:
  gamma_inv: {inertial: 0.001, gravity: 0.001}
agents:
  - id: 1
    plant: {type: urdf, file: ../robots/table1-agent1.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], links: ~}
  - id: 2
    plant: {type: urdf, file: ../robots/table1-agent2.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], links: ~}
  - id: 3
    plant: {type: urdf, file: ../robots/table1-agent3.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], links: ~}
  - id: 4
    plant: {type: urdf, file: ../robots/table1-agent4.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], links: ~}
