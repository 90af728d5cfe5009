"""Figure modules: each computes its data on import and plots it in one function."""
