"""How much of a phone's data is sourced, measured or estimated."""

from __future__ import annotations

from collections import Counter

from adapter.profile.schema import Profile


def provenance_counts(profile: Profile) -> Counter:
    """Counter of statuses over every phone number (body and both cameras)."""
    counts: Counter = Counter()
    groups = [profile.phone.body, profile.cameras.front, profile.cameras.back]
    for group in groups:
        for entry in group.statuses().values():
            counts[entry.status] += 1
    for zone in profile.phone.keep_out:  # two numbers each: start and length
        counts[zone.provenance.status] += 2
    return counts


def estimated_pct(profile: Profile) -> float:
    """Share of the phone's numbers that are estimates, in percent."""
    counts = provenance_counts(profile)
    total = sum(counts.values())
    return 100.0 * counts["estimated"] / total if total else 0.0


def estimated_fields(profile: Profile) -> list[str]:
    """Dotted YAML paths of every estimated number."""
    out = []
    for prefix, group in (
        ("phone.body", profile.phone.body),
        ("cameras.front", profile.cameras.front),
        ("cameras.back", profile.cameras.back),
    ):
        out += [
            f"{prefix}.{leaf}"
            for leaf, entry in group.statuses().items()
            if entry.status == "estimated"
        ]
    for i, zone in enumerate(profile.phone.keep_out):
        if zone.provenance.status == "estimated":
            out += [f"phone.keep_out[{i}].start_mm", f"phone.keep_out[{i}].length_mm"]
    return out
