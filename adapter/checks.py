"""The user's targets checked against an optics result: one `Check` per target.

Shared by `optimize` (which candidates meet the targets) and the design gate (does the
geometry that will be printed meet them). No CAD here.
"""

from __future__ import annotations

from dataclasses import dataclass

from adapter.profile.schema_design import Targets
from analysis.model import ModelResult


@dataclass(frozen=True)
class Check:
    """One named check: its measured value, its target and whether it passed (all as text for
    people; `number` and `limit` for scripts, None where undefined). An `advisory` check is
    reported like any other but does not fail the gate."""

    name: str
    passed: bool
    value: str
    target: str
    detail: str = ""
    number: float | None = None
    limit: float | None = None
    advisory: bool = False

    @property
    def blocks(self) -> bool:
        """Failed, and not advisory: the gate fails on it."""
        return not self.passed and not self.advisory

    def line(self) -> str:
        """'name: value (target ...)' and the detail, for the failure list and the report."""
        text = f"{self.name}: {self.value} (target {self.target})"
        return f"{text}; {self.detail}" if self.detail else text

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "passed": self.passed,
            "value": self.value,
            "target": self.target,
            "detail": self.detail,
            "number": self.number,
            "limit": self.limit,
            "advisory": self.advisory,
        }


def target_checks(result: ModelResult, targets: Targets) -> list[Check]:
    """d_min, common FOV and baseline of `result` against the profile's targets."""
    checks = []
    if result.d_min_m is None:
        checks.append(
            Check(
                "optics.d_min",
                False,
                "never (the views do not overlap enough)",
                f"<= {targets.max_d_min_m:g} m",
                result.d_min_reason or "",
                None,
                targets.max_d_min_m,
            )
        )
    else:
        checks.append(
            Check(
                "optics.d_min",
                result.d_min_m <= targets.max_d_min_m,
                f"{result.d_min_m:.3f} m",
                f"<= {targets.max_d_min_m:g} m",
                f"set by the {result.d_min_bound}",
                result.d_min_m,
                targets.max_d_min_m,
            )
        )
    fov = result.common_fov_pct
    checks.append(
        Check(
            "optics.common_fov",
            fov is not None and fov >= targets.min_common_fov_pct,
            "n/a" if fov is None else f"{fov:.1f} %",
            f">= {targets.min_common_fov_pct:g} %",
            "the paper's %FOV at d_min",
            fov,
            targets.min_common_fov_pct,
        )
    )
    checks.append(
        Check(
            "optics.baseline",
            result.baseline_mm >= targets.min_baseline_mm,
            f"{result.baseline_mm:.1f} mm",
            f">= {targets.min_baseline_mm:g} mm",
            "",
            result.baseline_mm,
            targets.min_baseline_mm,
        )
    )
    return checks
