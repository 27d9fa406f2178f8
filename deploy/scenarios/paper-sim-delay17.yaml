# Fig. 5(a), 6, 7: eq. 17 under the paper's time-varying delays.
extends: paper-sim-base.yaml
name: paper-sim-delay17
description: Section V.A with eq. 17 (Ks = 10) under T12 = T23 = 0.6 + 0.5 sin(t/2) s, T34 = T41 = 0.3 + 0.2 sin(t/2) s.
sync:
  law: eq17
  Ks: 10.0
  d: 0.5                # eq. 24: d^2 = 0.25 <= 1 - max dT/dt = 0.75 on every link
# T(t) = offset + amplitude sin(omega t + phase) [s], evaluated at the receiving time; both
# directions of a pair alike. max dT/dt = 0.25 (T12, T23) and 0.1 (T34, T41).
links:
  - {between: [1, 2], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - {between: [2, 3], delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}}
  - {between: [3, 4], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
  - {between: [4, 1], delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}
