"""Progress of the long commands on stderr: each stage's name as it starts and its time when it
ends (`  parts... 1.89 s`), so a build is never silent for long. `--quiet` gives a silent one.
stdout keeps the results only."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Prints stages to `stream` (stderr by default); `enabled=False` prints nothing."""

    def __init__(self, enabled: bool = True, stream: TextIO | None = None, indent: str = "  "):
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.indent = indent

    def say(self, text: str) -> None:
        """One whole line."""
        if self.enabled:
            print(text, file=self.stream, flush=True)

    def started(self, stage: str) -> None:
        if self.enabled:
            print(f"{self.indent}{stage}...", end="", file=self.stream, flush=True)

    def done(self, stage: str, seconds: float | None) -> None:
        """End the stage's line with its time, or "stopped" (`seconds` None: it raised)."""
        if self.enabled:
            end = "stopped" if seconds is None else f"{seconds:.2f} s"
            print(f" {end}", file=self.stream, flush=True)

    def step(self, name: str, fn, *args):
        """Run `fn(*args)` as stage `name` (the `step` seam of `adapter.build`)."""
        self.started(name)
        t0 = time.perf_counter()
        try:
            out = fn(*args)
        except BaseException:
            self.done(name, None)
            raise
        self.done(name, time.perf_counter() - t0)
        return out
