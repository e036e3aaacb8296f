%YAML:1.0
---
# For runs with junction-decoder models learned by `wayword train` (pass them with
# --models FILE or spotter.models): learned models score true words higher, so the
# acceptance must be stricter to keep the same precision. Measured in docs/RESULTS.md.
spotter:
   accept_score: 0.92
   short_word_score: 0.97
depth:
   pixel_sigma: 10
