"""Evaluation: the official SemanticKITTI SSC metric and the offline harness."""
