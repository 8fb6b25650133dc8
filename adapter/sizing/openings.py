"""The openings of the cradle's cavity, merged where they meet: a union-find over their names.
A cavity with k separate openings (after merging) adds k - 1 to the part's genus, which is how
`resolve_dims` counts the cradle's and `adapter.sizing.coupon` the cradle slice's."""

from __future__ import annotations


class Openings:
    """Named openings; `union` records that two meet (one opening); `count` the distinct ones."""

    def __init__(self, *names: str):
        self._parent: dict[str, str] = {n: n for n in names}

    def add(self, name: str) -> None:
        """A new opening (no-op for a known name)."""
        self._parent.setdefault(name, name)

    def find(self, name: str) -> str:
        """The name standing for `name`'s merged opening. Raises KeyError for an unknown name."""
        while self._parent[name] != name:
            name = self._parent[name]
        return name

    def union(self, a: str, b: str) -> None:
        """Openings `a` and `b` meet. Raises KeyError for an unknown name."""
        self._parent[self.find(a)] = self.find(b)

    def count(self) -> int:
        """How many separate openings there are after merging."""
        return len({self.find(n) for n in self._parent})
