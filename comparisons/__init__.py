"""Cross-model verification, the paper's figures and claims, the report, and the CLI."""
