# A seed that is no integer, with repeats to move it: yaml-cpp's conversion threw its own
# exception out of the planner (found by reading the path the campaign target drives).
scenario: ../scenarios/paper-sim-delay25.yaml
repeat: 2
vary:
  seed: [abc]
metrics: [sync_settle_time]
