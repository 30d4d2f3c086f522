"""Crashes as it is imported."""

raise RuntimeError("this plugin crashes at import")
