# An operator script that never ends (as a FIFO or a device would): read as the trace above was.
extends: operator-target.yaml
operator: {script: /dev/zero}
