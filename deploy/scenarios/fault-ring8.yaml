# Fault tests (docs/reliability.md): eight arms on a ring, Table I's four twice over (a fleet:
# agents 5-8 are copies of 1-4), eq. 25 with Ks = 10 and d = 0.5 (eq. 24: d^2 = 0.25 <= 1 - max dT/dt =
# 0.975). CHOICE: T(t) = 0.1 + 0.05 sin(t/2) s on every link, shorter than the paper's so that a
# dead neighbour's delayed data runs out before DDS's liveliness verdict and the whole failure
# policy (hold, fade, drop) shows; 20 s. tests/fault kills one agent mid-run and restarts it.
extends: paper-sim-base.yaml
name: fault-ring8
description: eight Table I arms on a ring, eq. 25 under T = 0.1 + 0.05 sin(t/2) s on every link.
sync:
  law: eq25
  Ks: 10.0
  d: 0.5
agents: []              # the fleet's; the base's four would override members 1-4
links: []               # the topology's links replace the base's ring
fleet:
  count: 8
  templates:
    - plant:            # Table I agent 1: 3-link, redundant
        type: planar_arm
        links:
          - {length: 1.2, mass: 1.1, inertia: 0.012}
          - {length: 0.9, mass: 0.8, inertia: 0.135}
          - {length: 0.8, mass: 0.5, inertia: 0.025}
      q0: [0.8, 1.2, 0.4]
      subtask: {type: joint_centering, gain: 20.0, joints: [1], targets: [1.0]}
    - plant:            # agent 2: 2-link
        type: planar_arm
        links:
          - {length: 1.5, mass: 1.2, inertia: 0.24}
          - {length: 1.4, mass: 0.6, inertia: 0.12}
      q0: [0.5, 0.8]
    - plant:            # agent 3: 2-link
        type: planar_arm
        links:
          - {length: 1.5, mass: 0.8, inertia: 0.035}
          - {length: 0.6, mass: 0.75, inertia: 0.08}
      q0: [-0.8, 1.8]
    - plant:            # agent 4: 3-link, redundant
        type: planar_arm
        links:
          - {length: 0.9, mass: 1.1, inertia: 0.12}
          - {length: 0.8, mass: 0.9, inertia: 0.023}
          - {length: 0.7, mass: 0.8, inertia: 0.31}
      q0: [1.7, 1.6, 0.9]
      subtask: {type: manipulability, gain: 1.0}
topology:
  type: ring            # 1-2-...-8-1, both directions of each pair alike
  link_defaults:
    delay: {offset: 0.1, terms: [{amplitude: 0.05, omega: 0.5}]}
