"""Headless Chromium for the report tests (Debian's `chromium`, installed by .ci/run)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--virtual-time-budget=5000",
]


def dump_dom(page: Path, profile_dir: Path) -> str:
    """The DOM of `page` after its scripts ran, as Chromium saw it offline."""
    result = subprocess.run(
        [CHROMIUM, *FLAGS, f"--user-data-dir={profile_dir}", "--dump-dom", page.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    )
    result.check_returncode()
    return result.stdout


def screenshot(page: Path, png: Path, profile_dir: Path, size: str = "1200,2000") -> None:
    subprocess.run(
        [
            CHROMIUM,
            *FLAGS,
            f"--user-data-dir={profile_dir}",
            f"--screenshot={png}",
            f"--window-size={size}",
            page.as_uri(),
        ],
        capture_output=True,
        timeout=120,
        check=True,
    )


WEBGL_FLAGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
"""Software WebGL (SwiftShader), opted into explicitly: headless Chromium has no GPU here."""
_IGNORED_CONSOLE = ("GPU stall due to ReadPixels", "GL Driver Message")
"""Chromium's own driver notes, logged through the console but not the page's messages."""


def run_page(page: Path, profile_dir: Path) -> tuple[str, list[str]]:
    """(the DOM after the page's scripts ran, the page's console messages that are errors or
    warnings), with WebGL in software, offline."""
    result = subprocess.run(
        [
            CHROMIUM,
            *FLAGS,
            *WEBGL_FLAGS,
            "--enable-logging=stderr",
            "--v=0",
            f"--user-data-dir={profile_dir}",
            "--dump-dom",
            page.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=180,
    )
    result.check_returncode()
    console = [
        line
        for line in result.stderr.splitlines()
        if "CONSOLE" in line
        and not any(s in line for s in _IGNORED_CONSOLE)
        and ("Uncaught" in line or "rror" in line or "arn" in line)
    ]
    return result.stdout, console


def attributes(dom: str, element_id_or_tag: str) -> dict[str, str]:
    """The attributes of the element with that id (or of the first such tag) in `dom`."""
    import re

    m = re.search(rf'<[a-z]+[^>]*\bid="{element_id_or_tag}"[^>]*>', dom) or re.search(
        rf"<{element_id_or_tag}\b[^>]*>", dom
    )
    if m is None:
        return {}
    return dict(re.findall(r'([a-z-]+)="([^"]*)"', m.group(0)))
