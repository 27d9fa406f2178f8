# Fault test (docs/reliability.md): the ring 1-2-3-4-1 split in two, {2, 3} and {4, 1}, for 3 s:
# links 1-2 and 3-4 down in both directions for samples sent in [8, 11] s. Each half stays a
# balanced, strongly connected pair, and synchronizes on its own until the ring heals.
extends: fault-partition-link.yaml
name: fault-split-ring
description: eq. 25 under the paper's delays, the ring split into {2, 3} and {4, 1} for samples sent in [8, 11] s.
links:
  - between: [1, 2]
    delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}
    faults: [{kind: down, start: 8.0, end: 11.0}]
  - {between: [2, 3], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - between: [3, 4]
    delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}
    faults: [{kind: down, start: 8.0, end: 11.0}]
  - {between: [4, 1], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
