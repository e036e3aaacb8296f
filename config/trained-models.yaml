%YAML:1.0
---
# For runs with junction-decoder models learned by `wayword train --no-counter-examples`
# (pass them with --models FILE or spotter.models): learned models score true words
# higher, and words that are not in the lexicon too (STAIRS as YEARS), so without the
# counter-examples the acceptance is stricter to keep precision at 0.98 (measured on five
# walks: 0.984-1.00 at 0.90 / 0.96; docs/BENCHMARKS.md). Models learned with their
# counter-examples (the default) need none of this: the pipeline's 0.88 / 0.95 holds.
spotter:
   accept_score: 0.90
   short_word_score: 0.96
