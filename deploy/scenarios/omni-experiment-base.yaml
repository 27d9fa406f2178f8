# Liu & Chopra, Section V.B: three PHANToM Omni devices (stylus removed, gimbal joints fixed: 3
# actuated joints each) on a balanced, strongly connected graph, tracking a 3-D path at 1 kHz.
# The omni-experiment-*.yaml scenarios extend this file.
#
# Units: SI (m, kg, s, rad, N m), as everywhere in tasksync. The paper prints the path in mm and
# its gains in the device's units (task space in mm, joint torques in mN m); each converted value
# below shows the printed one and the factor. Every choice the paper leaves open is marked CHOICE
# and listed in docs/omni.md.
name: omni-experiment-base
description: Section V.B set-up, eq. 25 on the directed cycle 1->2->3->1 under the paper's delays.
duration: 40.0          # [s] CHOICE: four periods of the path (the paper's figure spans are not printed)
dt: 0.001               # the Omni's 1 kHz servo rate
integrator:
  substeps: 1
output:
  sample_period: 0.01

# Xd(t) = (60 sin(0.2 pi t), 150 + 40 cos(0.2 pi t), 80) mm in the device frame (docs/omni.md:
# origin on the shoulder axis, y up, z towards the user).
trajectory:
  offset: [0.0, 0.150, 0.080]
  amplitude: [0.060, 0.040, 0.0]
  omega: [0.6283185307179586, 0.6283185307179586, 0.0]
  phase: [0.0, 1.5707963267948966, 0.0]

controller:
  Lambda: 10.0                    # printed diag{10, 10} for a 3-D task: CHOICE 10 on all three axes
  Kt: [1.0e-4, 1.5e-4, 1.5e-4]    # printed diag{0.1, 0.15, 0.15} mN m s/rad, x 1e-3
  KJ: [100.0, 150.0, 140.0]       # printed diag{0.1, 0.15, 0.14} mN m/mm^2 = N/mm, x 1e3 [N/m]
  # Printed Gamma^-1 = diag{0.01, 0.01, 0.001, 0.001, 0.005, 1.5, 2}: 7 entries for 8 parameters.
  # CHOICE: the two large ones belong to the gravity entries Theta7, Theta8 (Theta_hat(0) ~ 70-80
  # mN m there); the missing inertial entry Theta6 repeats Theta5's 0.005 (both are the elbow
  # plane's inertias). x 1e-3 because Theta is in SI and Y is unit-free in lengths and torques.
  gamma_inv: [1.0e-5, 1.0e-5, 1.0e-6, 1.0e-6, 5.0e-6, 5.0e-6, 1.5e-3, 2.0e-3]

# Printed Ks = 0.006 mN m/mm per (mm/s) = N s/mm, x 1e3 [N s/m]; d_ji = 0.7.
# Eq. 24: d^2 = 0.49 <= 1 - max dT/dt = 0.5 on the worst link (T23).
sync:
  law: eq25
  Ks: 6.0
  d: 0.7

# CHOICE: device effects (docs/omni.md): saturation at the device's peak force, 3.3 N, at the
# arm's 0.133 m lever, friction small against the 10-40 mN m of gravity, encoders of 15 000
# counts per joint turn (~0.06 mm at the tip), velocity from filtered differences at 50 Hz.
agents:
  - id: 1
    plant:
      type: phantom_omni
      device: &omni_device
        torque_limit: 0.44          # [N m]
        viscous_friction: 1.0e-4    # [N m s/rad]
        coulomb_friction: 2.0e-3    # [N m]
        encoder_resolution: 4.19e-4 # [rad] = 2 pi / 15000
        velocity_cutoff_hz: 50.0
    # CHOICE: initial angles are not printed; distinct ones 16-21 mm from Xd(0), inside the ranges.
    q0: [0.10, 1.80, 0.15]
    controller:
      theta_hat0: [1.0e-4, 0.0, 2.0e-4, 4.0e-4, 4.0e-4, 1.0e-4, 0.070, 0.080]  # printed x 1e-3
  - id: 2
    plant: {type: phantom_omni, device: *omni_device}
    q0: [-0.08, 1.92, 0.26]
    controller:
      theta_hat0: [1.0e-4, 0.0, 2.0e-4, 4.0e-4, 4.0e-4, 1.0e-4, 0.080, 0.060]
  - id: 3
    plant: {type: phantom_omni, device: *omni_device}
    q0: [0.04, 1.83, 0.12]
    controller:
      theta_hat0: [1.0e-4, 0.0, 2.0e-4, 4.0e-4, 4.0e-4, 1.0e-4, 0.075, 0.070]

# CHOICE: Fig. 1(b) is not in the text: the directed cycle 1 -> 2 -> 3 -> 1 (balanced: every
# agent sends one and receives one). T_ij is read as the delay from i to j; T(t) = offset +
# amplitude sin(omega t) [s].
links:
  - {from: 1, to: 2, delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 1.0}]}}
  - {from: 2, to: 3, delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 1.0}]}}
  - {from: 3, to: 1, delay: {offset: 0.4, terms: [{amplitude: 0.3, omega: 1.0}]}}
