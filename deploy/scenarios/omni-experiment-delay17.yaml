# Fig. 8(a): eq. 17 on three Omnis under the same delays (the paper: "abnormal oscillations").
extends: omni-experiment-base.yaml
name: omni-experiment-delay17
description: Section V.B with eq. 17 (Ks = 6 N s/m) on the directed cycle 1->2->3->1, T12 = 0.3 + 0.2 sin t, T23 = 0.6 + 0.5 sin t, T31 = 0.4 + 0.3 sin t s.
sync:
  law: eq17
