"""The rule language: grammar, syntax tree, parsing, name resolution, printing."""
