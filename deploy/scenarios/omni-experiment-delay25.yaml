# Fig. 8(b), 9, 10: eq. 25 on three Omnis under the paper's time-varying delays.
extends: omni-experiment-base.yaml
name: omni-experiment-delay25
description: Section V.B with eq. 25 (Ks = 6 N s/m, d = 0.7) on the directed cycle 1->2->3->1, T12 = 0.3 + 0.2 sin t, T23 = 0.6 + 0.5 sin t, T31 = 0.4 + 0.3 sin t s.
sync:
  law: eq25
