# Sixteen planar arms on an undirected ring: Table I's four agents as templates, cycled (agents
# 1, 5, 9, 13 are agent 1's arm, 2, 6, 10, 14 agent 2's, ...), unperturbed. eq. 25 with Ks = 10,
# d = 0.5 under delays shaped like the paper's: T(t) = T0 + (T0 - 0.1) sin(t/2) s per pair, T0
# drawn uniformly over [0.3, 0.6] s (the paper's 0.6 + 0.5 sin(t/2) and 0.3 + 0.2 sin(t/2) are
# the two ends). eq. 24: d^2 = 0.25 <= 1 - max dT/dt >= 0.75. docs/scenarios.md.
extends: paper-sim-base.yaml
name: fleet-ring-16
description: 16 Table I arms on an undirected ring, eq. 25 under paper-shaped delays (offsets over 0.3-0.6 s).
sync:
  law: eq25
  Ks: 10.0
  d: 0.5
agents: []              # no hand-written agents: the base's four would override members 1-4
links: []               # the topology's links replace the base's ring
fleet:
  count: 16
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
  type: ring            # 1-2-...-16-1, both directions of each pair alike
  link_defaults:
    delay: {offset: 0.45, terms: [{amplitude: 0.35, omega: 0.5}]}   # offset and amplitude set by spread
    spread: {offset: [0.3, 0.6], min_delay: 0.1, seed: 16}
