"""Speed: the benchmark, the MuJoCo C + numpy baseline, the scaling runs."""
