# A human operator drives agent 1 over a delayed link (the paper's future work, Section VII), on
# the paper's delay scenario (Fig. 5(b), eq. 25). docs/operator.md describes every key.
extends: paper-sim-delay25.yaml
name: operator-target
description: paper-sim-delay25 with an operator setting agent 1's Xd (target mode) over a 0.3 + 0.2 sin(t/2) s link.
operator:
  agent: 1              # the leader; the followers hear of the operator only through the ring
  mode: target          # the pointer sets the leader's Xd
  # CHOICE: the operator's link delays like the paper's shorter links (T34, T41).
  link: {delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
  limits:
    speed: 0.5          # largest |Xd'| the operator may command [m/s] (about the nominal path's)
    rate: 100           # commands per second the leader takes [1/s]
    # Targets are clamped into this box [m]: inside every agent's reach (checked at load).
    workspace: {min: [0.9, 0.6], max: [1.6, 1.3]}
  smoothing: 0.1        # target filter time constant [s]
  release: 0.5          # return to the nominal Xd after letting go, time constant [s]
  # The leader's reference relayed through the graph (delayed like r_j): the followers follow the
  # operator too. CHOICE: the leader's own smoothing.
  followers: {share: true, smoothing: 0.1}
