# A delay trace that never ends: /dev/zero has no size and no newline. It was read line by line
# until memory ran out (8.8 s and 549 MB in the release build, then a refusal only when the
# allocator gave up).
extends: paper-sim-delay25.yaml
links:
  - {between: [1, 2], delay: {trace: /dev/zero}}
