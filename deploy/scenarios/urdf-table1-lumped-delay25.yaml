# paper-sim-delay25 with Table I's arms loaded from URDF (deploy/robots/table1-agent{1..4}.urdf)
# and controlled through the planar lumped regressor: Theta = P Theta_std from each URDF's
# inertials (PlanarArmRegressor::parameters_from_chain), the paper's gains unchanged. The URDF
# plant (articulated-body dynamics, chain kinematics) is the only difference, so the summary
# agrees with paper-sim-delay25 to rounding (UrdfTableOne.LumpedRegressorMatchesPaperSimDelay25,
# docs/robots.md, "Cross-check against Table I"). urdf-table1-delay25 is the same plant with the
# generic regressor.
extends: paper-sim-delay25.yaml
name: urdf-table1-lumped-delay25
description: paper-sim-delay25 with the Table I arms as URDF and the planar lumped regressor.
agents:
  - id: 1
    plant: {type: urdf, file: ../robots/table1-agent1.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], regressor: planar_lumped, links: ~}
  - id: 2
    plant: {type: urdf, file: ../robots/table1-agent2.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], regressor: planar_lumped, links: ~}
  - id: 3
    plant: {type: urdf, file: ../robots/table1-agent3.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], regressor: planar_lumped, links: ~}
  - id: 4
    plant: {type: urdf, file: ../robots/table1-agent4.urdf, root: base, tip: tool, task: planar, gravity: [0, -9.8, 0], regressor: planar_lumped, links: ~}
