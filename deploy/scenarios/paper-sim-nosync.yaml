# Fig. 2(a), 3(a-like): independent tracking, Ks = 0.
extends: paper-sim-base.yaml
name: paper-sim-nosync
description: Section V.A without synchronization (Ks = 0), no delays.
sync:
  law: none
  Ks: 0.0
