# Fig. 3(a), 4 (without sub-task): eq. 17, no delays, psi = 0 on every agent.
extends: paper-sim-base.yaml
name: paper-sim-nosubtask
description: Section V.A with eq. 17 (Ks = 10), no delays, no sub-tasks.
agents:                 # agents merge with the base by id
  - {id: 1, subtask: {type: none}}
  - {id: 4, subtask: {type: none}}
