"""Analysis of results: comparison with experiments."""
