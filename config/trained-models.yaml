%YAML:1.0
---
# For runs with junction-decoder models learned by `wayword train` (pass them with
# --models FILE or spotter.models): learned models score true words higher, so the
# acceptance can be stricter; their proposal windows are loose, so a word's centre is
# trusted to 10 px rather than 3. Measured in docs/RESULTS.md.
spotter:
   accept_score: 0.89
   short_word_score: 0.96
depth:
   pixel_sigma: 10
