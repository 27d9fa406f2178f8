# A human operator pulls agent 1's end effector over a delayed link (force mode: tau_ext = J^T F,
# a spring-damper from the pointer), on operator-target's set-up (paper-sim-delay25, eq. 25).
# A scripted pointer: `tasksync run operator-force.yaml --set operator.script=operator-drag.txt`.
# docs/operator.md describes every key.
extends: operator-target.yaml
name: operator-force
description: operator-target with the operator's pointer pulling agent 1 through a 50 N/m spring (force mode) instead of setting its Xd.
operator:
  mode: force           # the pointer pulls the leader; its Xd stays nominal
  # CHOICE: a spring of the order of the leader's own task-space stiffness under eq. 8 (about
  # K_t Lambda (J J^T)^-1 + K_J: 20-60 N/m on this path), so a held pointer moves it about half-way;
  # damping on the relative rate (a virtual coupling); |F| at most 20 N.
  force: {stiffness: 50.0, damping: 10.0, max: 20.0}
  # The leader keeps its nominal Xd, so there is no operator reference to relay to the followers
  # (operator-target shares it; force mode refuses that).
  followers: {share: false}
