"""Broken plugins, each wrong in one way, for the bad-input catalogue. They are found as entry points
only when this folder is on PYTHONPATH (the catalogue's cases that name {bad_plugins})."""
