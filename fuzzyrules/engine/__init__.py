"""The compiled engine: membership families, operators, rule strengths, consequents."""
