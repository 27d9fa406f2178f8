# Fault test (docs/reliability.md): the paper's delay run with eq. 25, and link 1-2 down in both
# directions for 3 s. CHOICE: the cut is on samples sent in [8, 11] s, by the netem shim's `down`
# fault, so it is the same in `sim`, over DDS and in real time; deploy/netns/lan.sh cuts a real
# veth link with iptables instead. The failure policy is the default one (docs/scenarios.md).
extends: paper-sim-delay25.yaml
name: fault-partition-link
description: eq. 25 under the paper's delays, link 1-2 down in both directions for samples sent in [8, 11] s.
sync:
  law: eq25
  Ks: 10.0
  d: 0.5
links:
  - between: [1, 2]
    delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}
    faults: [{kind: down, start: 8.0, end: 11.0}]
  - {between: [2, 3], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - {between: [3, 4], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
  - {between: [4, 1], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
