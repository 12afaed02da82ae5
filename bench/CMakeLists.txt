# Benchmarks are added with the features they measure.
