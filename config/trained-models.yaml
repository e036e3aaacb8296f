%YAML:1.0
---
# For runs with junction-decoder models learned by `wayword train` (pass them with
# --models FILE or spotter.models): learned models score true words higher, and words
# that are not in the lexicon too (STAIRS as YEARS), so the acceptance is stricter to
# keep precision at 0.98 (0.88 / 0.95 with rendered models alone). Measured in
# docs/BENCHMARKS.md and docs/RESULTS.md.
spotter:
   accept_score: 0.90
   short_word_score: 0.96
depth:
   pixel_sigma: 10
