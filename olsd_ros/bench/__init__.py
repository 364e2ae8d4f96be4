"""The benchmark: generation scores, the sparse-vs-dense comparison, and the `olsd bench` configs and report."""
