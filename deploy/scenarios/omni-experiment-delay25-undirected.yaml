# The undirected variant of the experiment's graph: each pair talks both ways, with the same delay
# in both directions.
extends: omni-experiment-base.yaml
name: omni-experiment-delay25-undirected
description: Section V.B with eq. 25 on the undirected ring 1-2-3-1, T12 = 0.3 + 0.2 sin t, T23 = 0.6 + 0.5 sin t, T31 = 0.4 + 0.3 sin t s both ways.
links:
  - {between: [1, 2], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 1.0}]}}
  - {between: [2, 3], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 1.0}]}}
  - {between: [3, 1], delay: {offset: 0.4, terms: [{amplitude: 0.3, omega: 1.0}]}}
