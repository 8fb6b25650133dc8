"""Phone profiles: strict YAML, `extends`, `--set` overrides and the pydantic schema.

`load_profile(path, overrides)` is the one entry point; it raises `adapter.errors.ProfileError`.
Nothing here imports build123d.
"""

from adapter.profile.loader import load_profile, load_profile_data

__all__ = ["load_profile", "load_profile_data"]
