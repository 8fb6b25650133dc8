"""The stray-light hood on every library phone: each profile built and gated without the hood
(its default) and with it (`--set design.hood.enabled=true`), one table row per camera: the
share of the picture that looks past the mirror (worst slider position) without and with the
hood, the hood's nearest distance to any view's rays, its mass and the whole adapter's mass
added (printed parts, PLA at the profile's filament density), and whether the whole gate
passes with the hood.

Run: python bench/bench_hood.py [PROFILE ...] (default: every phones/*.yaml). About 1 min per
profile on a 2-core machine.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def gate_of(path: Path, hood: bool):
    from adapter.build import build_and_gate
    from adapter.design import resolve
    from adapter.profile.loader import load_profile

    sets = ["design.hood.enabled=true"] if hood else []
    built, _, gate = build_and_gate(resolve(load_profile(path, sets)))
    return built, gate


def grams(built) -> float:
    from adapter.cad.assembly import PRINTED_PARTS

    density = built.design.printer.filament_density_g_cm3
    return sum(built.meshes[n].volume for n in PRINTED_PARTS) * density / 1000


def main(argv: list[str]) -> int:
    paths = [Path(a) for a in argv] or sorted((ROOT / "phones").glob("*.yaml"))
    print(
        "| phone | camera | stray without | stray with | hood nearest ray | hood g | "
        "adapter g added | gate with hood |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for path in paths:
        off_built, off_gate = gate_of(path, False)
        on_built, on_gate = gate_of(path, True)
        checks = {c.name: c for c in on_gate.checks}
        plain = {c.name: c for c in off_gate.checks}
        added = grams(on_built) - grams(off_built)
        verdict = "pass" if on_gate.passed else "FAIL: " + "; ".join(on_gate.failures())
        for cam in ("front", "back"):
            hood = checks[f"occlusion.hood.{cam}"]
            mass = hood.detail.rsplit(", ", 1)[-1].split(";")[0]
            print(
                f"| {path.stem} | {cam} | {plain[f'optics.stray_view.{cam}'].number:.1f} % | "
                f"{checks[f'optics.stray_view.{cam}'].number:.1f} % | {hood.number:.2f} mm | "
                f"{mass} | {added:.1f} | {verdict} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
