# 128 planar arms: Table I's four agents as templates, cycled, each member's link masses and
# inertias perturbed by a seeded factor uniform in [0.9, 1.1] and its link lengths in
# [0.98, 1.02], q0 offset uniformly within +-0.05 rad per joint. CHOICE: lengths +-2 %, not 10 %:
# Table I's agent 3 reaches 2.1 m and the path goes out to 2.0 m, so a member 10 % shorter could
# not follow it (the loader rejects such a fleet). A random balanced digraph of out-degree 2 (the
# union of two edge-disjoint random Hamiltonian cycles); eq. 25 with Ks = 10, d = 0.5 under
# delays shaped like the paper's: T(t) = T0 + (T0 - 0.1) sin(t/2) s per directed link, T0 drawn
# uniformly over [0.3, 0.6] s. 20 s. docs/scenarios.md.
extends: paper-sim-base.yaml
name: fleet-128
description: 128 perturbed Table I arms on a random balanced digraph of out-degree 2, eq. 25 under paper-shaped delays.
sync:
  law: eq25
  Ks: 10.0
  d: 0.5
agents: []              # no hand-written agents: the base's four would override members 1-4
links: []               # the topology's links replace the base's ring
fleet:
  count: 128
  seed: 128
  perturb: {mass: 0.1, inertia: 0.1, length: 0.02, q0: 0.05}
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
  type: random_balanced
  degree: 2             # every agent sends to 2 and receives from 2
  seed: 128
  link_defaults:
    delay: {offset: 0.45, terms: [{amplitude: 0.35, omega: 0.5}]}   # offset and amplitude set by spread
    spread: {offset: [0.3, 0.6], min_delay: 0.1, seed: 128}
