"""The linter: what a check sees, the checks by family, their registry and docs."""
