# A list as a mapping key, as the scenario fuzz target mutated a shipped link ({between: 21 ,[],
# ...}): yaml-cpp's conversion of the key threw its own exception past every reader, and `check`
# ended with exit 1, "yaml-cpp: error at line 1, column 1: bad conversion", naming nothing.
extends: paper-sim-delay25.yaml
links:
  - {between: 21 ,[], delay: {offset: 0.3}}
