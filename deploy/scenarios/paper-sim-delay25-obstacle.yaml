# Issue 28: obstacle avoidance in the null space of the paper's redundant agent 1 (3 links), under
# the delays of Fig. 5(b). A sphere sits beside the arc its elbow (joint 2's origin, 1.2 m from the
# base) sweeps while it tracks; the joint centring of paper-sim-delay25 stays, the barrier is added.
extends: paper-sim-delay25.yaml
name: paper-sim-delay25-obstacle
description: paper-sim-delay25 with agent 1's elbow kept 0.2 m from a sphere beside its path (obstacle_avoidance after joint centring).
agents:
  - id: 1
    subtask:
      - {type: joint_centering, gain: 20.0, joints: [1], targets: [1.0]}
      - type: obstacle_avoidance
        gain: 8.0
        clearance: 0.2
        influence: 0.9
        obstacles:
          - {shape: sphere, centre: [0.5758, 1.3525], radius: 0.1}   # 1.47 m from the base at 1.168 rad
