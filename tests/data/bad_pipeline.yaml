%YAML:1.0
---
# a misspelt key: wayword run must name it
mapper:
   gate: 3
