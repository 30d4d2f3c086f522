"""Walking nested data (records, YAML tables) without recursion: a hostile file cannot exhaust the stack."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any


def walk(value: Any) -> Iterator[tuple[Any, int]]:
    """``value`` and every value nested in it (a dict's values, a list's items), each with its depth
    (``value`` itself: 1); lazily, so a caller can stop at a limit before a huge structure is expanded."""
    stack = [(value, 1)]
    while stack:
        node, depth = stack.pop()
        yield node, depth
        children = node.values() if isinstance(node, dict) else node if isinstance(node, list) else ()
        stack.extend((child, depth + 1) for child in children)


def depth(value: Any) -> int:
    """How deep ``value``'s dicts and lists nest (a scalar: 0). Only containers are stacked: a record's
    curves are long lists of numbers."""
    deepest, stack = 0, [(value, 1)] if isinstance(value, (dict, list)) else []
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        children = node.values() if isinstance(node, dict) else node
        stack.extend((child, level + 1) for child in children if isinstance(child, (dict, list)))
    return deepest
