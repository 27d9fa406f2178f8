# Liu & Chopra, Section V.A: four planar arms (Table I) on the undirected ring 1-2-3-4-1.
# The five paper-sim-*.yaml scenarios extend this file and change only what differs.
# Units: SI (m, kg, s, rad). Every choice the paper leaves open is marked CHOICE and listed in
# docs/simulation.md.
name: paper-sim-base
description: Section V.A set-up without delays, eq. 17 with Ks = 10.
duration: 20.0          # [s]
dt: 0.001               # control step [s] (1 kHz)
integrator:
  substeps: 1           # RK4 steps per control step; u held over the step
output:
  sample_period: 0.01   # timeseries.csv row spacing [s]

# Xd(t) = (1.2 + 0.5 sin t, 1 + 0.3 cos t) [m]. CHOICE: the paper prints "cm" with link lengths
# of about 1, so lengths and path are read in one unit, metres.
trajectory:
  offset: [1.2, 1.0]
  amplitude: [0.5, 0.3]
  omega: [1.0, 1.0]
  phase: [0.0, 1.5707963267948966]

controller:
  Kt: 5.0               # K_t = 5 I
  Lambda: 10.0          # Lambda = 10 I
  KJ: 2.0               # K_J = 2 I
  # CHOICE: Gamma^-1 is not printed. 0.001 on the inertial D entries, 1.0 on the gravity G entries
  # (Gamma^-1 = I diverges within 0.02 s: the inertial columns of Y carry the reference
  # accelerations a, tens to hundreds of rad/s^2 in the first milliseconds).
  gamma_inv: {inertial: 0.001, gravity: 1.0}
  theta_hat0_scale: 0.8 # CHOICE: Theta_hat(0) = 0.8 Theta_true

sync:
  law: eq17
  Ks: 10.0
  d: 0.5                # d_ji for eq. 25 (all links alike, as in the paper)

agents:
  - id: 1               # 3-link, redundant
    plant:
      type: planar_arm
      links:
        - {length: 1.2, mass: 1.1, inertia: 0.012}
        - {length: 0.9, mass: 0.8, inertia: 0.135}
        - {length: 0.8, mass: 0.5, inertia: 0.025}
    q0: [0.8, 1.2, 0.4]
    # psi_1 = (-20 (q_11 - 1), 0, 0): drives the first joint to 1 rad.
    subtask: {type: joint_centering, gain: 20.0, joints: [1], targets: [1.0]}
  - id: 2               # 2-link
    plant:
      type: planar_arm
      links:
        - {length: 1.5, mass: 1.2, inertia: 0.24}
        - {length: 1.4, mass: 0.6, inertia: 0.12}
    q0: [0.5, 0.8]
  - id: 3               # 2-link
    plant:
      type: planar_arm
      links:
        - {length: 1.5, mass: 0.8, inertia: 0.035}
        - {length: 0.6, mass: 0.75, inertia: 0.08}
    q0: [-0.8, 1.8]
  - id: 4               # 3-link, redundant
    plant:
      type: planar_arm
      links:
        - {length: 0.9, mass: 1.1, inertia: 0.12}
        - {length: 0.8, mass: 0.9, inertia: 0.023}
        - {length: 0.7, mass: 0.8, inertia: 0.31}
    q0: [1.7, 1.6, 0.9]
    # psi_4 = grad_q det(J_4 J_4^T): increases manipulability. CHOICE: gain 1.
    subtask: {type: manipulability, gain: 1.0}

# Undirected ring: `between` makes both directions, with the same delay model.
links:
  - {between: [1, 2]}
  - {between: [2, 3]}
  - {between: [3, 4]}
  - {between: [4, 1]}
