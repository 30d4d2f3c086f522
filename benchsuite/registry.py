"""One generic registry per kind (tasks, algorithms, metrics), filled by plugins through hooks."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Generic, TypeVar

from .errors import DuplicateIdError, UnknownIdError

T = TypeVar("T")


@dataclass(frozen=True)
class Entry(Generic[T]):
    item: T
    plugin: str  # the plugin (entry-point name) that registered it


class Registry(Generic[T]):
    def __init__(self, kind: str):
        self.kind = kind
        self._entries: dict[str, Entry[T]] = {}

    def add(self, item: T, plugin: str) -> None:
        key = item.id
        if key in self._entries:
            other = self._entries[key].plugin
            raise DuplicateIdError(f"{self.kind} {key!r} from plugin {plugin!r} is already registered by plugin {other!r}")
        self._entries[key] = Entry(item, plugin)

    def replace(self, key: str, item: T) -> None:
        """The same plugin's ``key``, replaced (`plugins.live`: with its code)."""
        self._entries[key] = Entry(item, self.plugin_of(key))

    def remove_plugin(self, plugin: str) -> None:
        self._entries = {k: e for k, e in self._entries.items() if e.plugin != plugin}

    def get(self, key: str) -> T:
        if key not in self._entries:
            raise UnknownIdError(self.kind, key, self._entries)
        return self._entries[key].item

    def plugin_of(self, key: str) -> str:
        self.get(key)
        return self._entries[key].plugin

    def ids(self) -> list[str]:
        return sorted(self._entries)

    def __iter__(self) -> Iterator[T]:
        return (self._entries[k].item for k in self.ids())

    def __contains__(self, key: str) -> bool:
        return key in self._entries

    def by_plugin(self, plugin: str) -> list[str]:
        return sorted(k for k, e in self._entries.items() if e.plugin == plugin)
