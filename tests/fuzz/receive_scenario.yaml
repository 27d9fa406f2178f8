# The scenario of the receive-path fuzz target (receive_fuzzer.cpp): four planar arms on a
# ring, with every receive path of docs/netem.md on some link, so that whichever agent the input
# picks, its two incoming links differ:
#   1 <-> 2  impaired (jitter, bursty loss, duplication, reordering) behind an adaptive,
#            interpolating jitter buffer with an age cap;
#   2 <-> 3  reordering, played in arrival order (no buffer);
#   3 <-> 4  jitter behind a fixed, interpolating playout delay;
#   4 <-> 1  the paper's delay operator (time-varying delay, no impairment).
# The fuzzer tests the receive path, not the arms (it holds them still), so the numbers serve
# it: a 10 ms step puts the delays at a few steps, so that short inputs reach every buffer
# state; two-link arms (Table I's arms 2 and 3) keep the step cheap; small buffers keep a fresh
# receiver per input cheap; 2 s (200 steps) bounds the work of one input.
name: fuzz-receive-path
description: receive paths under fuzzing
duration: 2.0
dt: 0.01
trajectory:
  offset: [1.2, 1.0]
  amplitude: [0.5, 0.3]
  omega: [1.0, 1.0]
  phase: [0.0, 1.5707963267948966]
controller:
  Kt: 5.0
  Lambda: 10.0
  KJ: 2.0
  gamma_inv: {inertial: 0.001, gravity: 1.0}
  theta_hat0_scale: 0.8
sync: {law: eq25, Ks: 10.0, d: 0.5}
agents:
  - id: 1
    plant: &arm2
      type: planar_arm
      links:
        - {length: 1.5, mass: 1.2, inertia: 0.24}
        - {length: 1.4, mass: 0.6, inertia: 0.12}
    q0: [0.5, 0.8]
  - id: 2
    plant: &arm3
      type: planar_arm
      links:
        - {length: 1.5, mass: 0.8, inertia: 0.035}
        - {length: 0.6, mass: 0.75, inertia: 0.08}
    q0: [-0.8, 1.8]
  - id: 3
    plant: *arm2
    q0: [0.6, 0.7]
  - id: 4
    plant: *arm3
    q0: [-0.7, 1.7]
links:
  - between: [1, 2]
    delay: {offset: 0.05, terms: [{amplitude: 0.02, omega: 2.0}]}
    jitter: {kind: normal, scale: 0.015, bound: 0.04}
    loss: {kind: gilbert_elliott, good_to_bad: 0.05, bad_to_good: 0.3}
    duplicate: 0.1
    reorder: {probability: 0.1, delay: 0.03}
    buffer: {adaptive: true, playout_delay: 0.01, window: 0.5, interpolate: true, max_age: 0.3}
  - between: [2, 3]
    reorder: {probability: 0.2, delay: 0.02}
    buffer: {arrival_order: true}
  - between: [3, 4]
    jitter: {kind: uniform, scale: 0.012, bound: 0.012}
    buffer: {playout_delay: 0.02, interpolate: true}
  - between: [4, 1]
    delay: {offset: 0.06, terms: [{amplitude: 0.03, omega: 1.0}]}
