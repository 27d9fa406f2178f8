# A base file that is no regular file: a device or a FIFO has no size, so the size limit did not
# apply, and /dev/stdin or a FIFO blocked `check` for ever (/dev/zero itself stopped yaml-cpp at
# its first NUL).
extends: /dev/zero
