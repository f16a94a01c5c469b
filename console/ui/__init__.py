"""The operator console: a Textual app that reaches the engine only through its client API."""
