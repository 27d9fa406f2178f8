# A mixed fleet from URDF in one 3-D task space: two PUMA 560 (6 joints) and two Franka Panda
# (7 joints) on the ring 1-2-3-4-1 with the paper's time-varying delays and eq. 25
# (docs/robots.md). Every arm is redundant for a 3-D position task: each runs the manipulability
# sub-task of eq. 20-21. Units: SI. CHOICEs are listed in docs/robots.md.
name: urdf-fleet-delay25
description: 2 PUMA 560 + 2 Panda (URDF), 3-D position tasks with the manipulability sub-task, eq. 25 under the paper's delays.
duration: 20.0
dt: 0.001
integrator:
  substeps: 1
output:
  sample_period: 0.01

# CHOICE: a circle tilted in z, inside both arms' workspaces (each arm's root frame: the PUMA's
# shoulder frame, the Panda's link 0), reached without nearing a joint limit.
trajectory:
  offset: [0.55, 0.15, 0.35]
  amplitude: [0.1, 0.1, 0.05]
  omega: [1.0, 1.0, 1.0]
  phase: [0.0, 1.5707963267948966, 0.0]

controller:
  Lambda: 10.0
  KJ: 2.0
  # CHOICE: 0.001 on the inertial parameters (see urdf-table1-delay25), 0.01 on the gravity
  # ones: with 0.001 the 0.8 Theta gravity error stayed uncompensated over 20 s (campaign
  # deploy/campaigns/urdf-fleet-settle.yaml, docs/robots.md).
  gamma_inv: {inertial: 0.001, gravity: 0.01}
  theta_hat0_scale: 0.8

sync:
  law: eq25
  Ks: 10.0
  d: 0.5

agents:
  - id: 1
    plant: {type: urdf, file: ../robots/puma560.urdf, root: base, tip: tool, task: position}
    q0: [0.0, -0.8, 2.2, 0.0, 0.5, 0.0]
    subtask: {type: manipulability, gain: 1.0}
    # CHOICE: K_t per joint inside the zero-order-hold limit dt K_t / M_jj < 2 (FACTS.md): the
    # wrist's M_jj are ~1e-4 kg m^2 without the motors' rotor inertia. 25 on the heavy joints
    # (5 left a static gravity error r ~ dg / K_t; 50 with the Panda's 50 diverged, see the campaign).
    controller: {Kt: [25.0, 25.0, 10.0, 0.02, 0.02, 0.02]}
  - id: 2
    plant: {type: urdf, file: ../robots/panda.urdf, root: base, tip: tool, task: position}
    q0: [0.0, 0.1, 0.0, -2.0, 0.0, 2.1, 0.8]
    subtask: {type: manipulability, gain: 1.0}
    controller: {Kt: [25.0, 25.0, 25.0, 25.0, 1.0, 1.0, 0.5]}
  - id: 3
    plant: {type: urdf, file: ../robots/puma560.urdf, root: base, tip: tool, task: position}
    q0: [0.3, -0.6, 2.4, 0.3, 0.4, 0.2]
    subtask: {type: manipulability, gain: 1.0}
    controller: {Kt: [25.0, 25.0, 10.0, 0.02, 0.02, 0.02]}
  - id: 4
    plant: {type: urdf, file: ../robots/panda.urdf, root: base, tip: tool, task: position}
    q0: [0.4, 0.2, 0.1, -2.1, 0.2, 2.3, 0.5]
    subtask: {type: manipulability, gain: 1.0}
    controller: {Kt: [25.0, 25.0, 25.0, 25.0, 1.0, 1.0, 0.5]}

links:
  - {between: [1, 2], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - {between: [2, 3], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - {between: [3, 4], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
  - {between: [4, 1], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
