# Fig. 2(b), 3(b), 4: eq. 17 with Ks = 10, no delays, both sub-tasks on.
extends: paper-sim-base.yaml
name: paper-sim-sync
description: Section V.A with eq. 17 (Ks = 10), no delays, sub-tasks on agents 1 and 4.
