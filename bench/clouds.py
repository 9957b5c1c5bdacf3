"""The generated clouds the benchmarks share: tec-synth arguments, seeded (the same bytes every
run). HELD_OUT are never used to choose a default (threads, Laplacian size, the block solver's
threshold), only to check one; the scripts that use them import them from here so that their
tables speak of the same clouds."""

HELD_OUT = {
    "saddle15k": ["-s", "saddle", "-n", "15000", "--noise", "0.0003", "--seed", "21"],
    "torus25k": ["-s", "torus", "-n", "25000", "--sampling", "uneven", "--seed", "22"],
    "strip40k": ["-s", "strip", "-n", "40000", "--holes", "3", "--seed", "23"],
}
