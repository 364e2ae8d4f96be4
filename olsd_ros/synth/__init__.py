"""Procedural scenes (streets, rooms) and a ray-cast LiDAR that write SemanticKITTI-format sequences.

Entry points: `synthesize` (sequences 00..N-1) and `synthesize_sequence` (one) in `writer`;
`olsd synth` on the command line.
"""

from olsd_ros.synth.writer import SynthError, SynthOptions, synthesize, synthesize_sequence

__all__ = ["SynthError", "SynthOptions", "synthesize", "synthesize_sequence"]
