"""Screens of the operator console: the main screen and its modal dialogs."""
