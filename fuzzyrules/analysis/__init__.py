"""Analyses of a loaded rule base: coverage of the input domain, stated expectations."""
