# Fig. 2(a): independent tracking, Ks = 0 (sub-tasks on, as in the base).
extends: paper-sim-base.yaml
name: paper-sim-nosync
description: Section V.A without synchronization (Ks = 0), no delays.
sync:
  law: none
  Ks: 0.0
