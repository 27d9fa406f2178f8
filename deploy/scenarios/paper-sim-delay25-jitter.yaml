# The paper's delay run with eq. 25, plus on every link bounded normal jitter (sigma = 20 ms, at
# most +-60 ms: enough to reorder samples sent 1 ms apart) and 5 % Bernoulli loss, received
# through the jitter buffer. CHOICE: adaptive playout, P = (largest delay seen over the last
# 1 s) + 10 ms, changing at most at 0.5 s/s, with interpolation: every sample has arrived before
# it plays, and the effective delay T^ = P keeps dT^/dt <= 0.5 < 1 (eq. 22) although the raw
# jittered delay does not. Seeded: `seed` below.
extends: paper-sim-delay25.yaml
name: paper-sim-delay25-jitter
description: eq. 25 under the paper's delays plus normal jitter (sigma 20 ms, bound 60 ms) and 5 % loss, jitter buffer on.
seed: 7
links:
  - between: [1, 2]
    delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}
    jitter: {kind: normal, scale: 0.02, bound: 0.06}
    loss: {kind: bernoulli, probability: 0.05}
    buffer: {adaptive: true, playout_delay: 0.01, interpolate: true}
  - between: [2, 3]
    delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}
    jitter: {kind: normal, scale: 0.02, bound: 0.06}
    loss: {kind: bernoulli, probability: 0.05}
    buffer: {adaptive: true, playout_delay: 0.01, interpolate: true}
  - between: [3, 4]
    delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}
    jitter: {kind: normal, scale: 0.02, bound: 0.06}
    loss: {kind: bernoulli, probability: 0.05}
    buffer: {adaptive: true, playout_delay: 0.01, interpolate: true}
  - between: [4, 1]
    delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}
    jitter: {kind: normal, scale: 0.02, bound: 0.06}
    loss: {kind: bernoulli, probability: 0.05}
    buffer: {adaptive: true, playout_delay: 0.01, interpolate: true}
