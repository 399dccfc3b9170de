"""Command-line interface: the only layer that prints, and maps errors to exit codes."""
