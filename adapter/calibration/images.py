"""Image pairs for calibration: `NAME_front.EXT` and `NAME_back.EXT` in one folder (PNG or
JPEG), read upright by their EXIF orientation, as grey images.

Raises ProfileError (exit 2, one line naming the file) for a missing partner, an unreadable
image, sizes that differ within one camera, or a folder without pairs.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adapter.errors import ProfileError

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
MAX_IMAGE_PIXELS = 200_000_000
"""Largest image read (pixels): well above any phone camera, below a decompression bomb."""

EXIF_ORIENTATION_TAG = 0x0112
EXIF_ORIENTATION = {
    1: "none",
    2: "mirrored left-right",
    3: "rotated 180 deg",
    4: "mirrored top-bottom",
    5: "mirrored and rotated 90 deg",
    6: "rotated 90 deg clockwise",
    7: "mirrored and rotated 270 deg",
    8: "rotated 90 deg counter-clockwise",
}
"""What each EXIF orientation value applies to make the image upright."""

_NAME = re.compile(r"^(?P<name>.+)_(?P<side>front|back)$", re.IGNORECASE)


@dataclass(frozen=True)
class LoadedImage:
    """One image as the phone saved it, made upright by EXIF (grey, uint8)."""

    path: Path
    gray: np.ndarray
    exif_orientation: int

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return int(self.gray.shape[1]), int(self.gray.shape[0])

    @property
    def orientation_applied(self) -> str:
        return EXIF_ORIENTATION.get(self.exif_orientation, "none")


def find_pairs(folder: Path) -> dict[str, dict[str, Path]]:
    """{name: {"front": path, "back": path}} sorted by name. Raises ProfileError for a folder
    that does not exist, an image without its partner or two images for one side."""
    if not folder.is_dir():
        raise ProfileError.single(str(folder), "", "not a folder of image pairs")
    found: dict[str, dict[str, Path]] = {}
    for p in sorted(folder.iterdir()):
        m = _NAME.match(p.stem)
        if not (p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES and m):
            continue
        side = m.group("side").lower()
        entry = found.setdefault(m.group("name"), {})
        if side in entry:
            raise ProfileError.single(str(p), "", f"a second {side} image for {m.group('name')!r}")
        entry[side] = p
    for name, sides in found.items():
        for side in ("front", "back"):
            if side not in sides:
                other = next(iter(sides.values()))
                raise ProfileError.single(
                    str(other), "", f"no {name}_{side}.png/.jpg beside it: pairs need both views"
                )
    if not found:
        raise ProfileError.single(
            str(folder), "", "no image pairs NAME_front.EXT / NAME_back.EXT (PNG or JPEG) in it"
        )
    return dict(sorted(found.items()))


def load_image(path: Path) -> LoadedImage:
    """Read one image upright (EXIF orientation applied) as grey. Raises ProfileError if it
    cannot be read."""
    from PIL import Image, ImageOps, UnidentifiedImageError

    Image.MAX_IMAGE_PIXELS = MAX_IMAGE_PIXELS
    try:
        with Image.open(path) as im:
            orientation = int(im.getexif().get(EXIF_ORIENTATION_TAG, 1) or 1)
            upright = ImageOps.exif_transpose(im)
            gray = np.asarray(upright.convert("L"), dtype=np.uint8)
    except (OSError, UnidentifiedImageError, ValueError, Image.DecompressionBombError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ProfileError.single(str(path), "", f"cannot read the image: {reason}") from None
    return LoadedImage(path, gray, orientation if orientation in EXIF_ORIENTATION else 1)


def flip(gray: np.ndarray, flip_axis: int) -> np.ndarray:
    """The image mirrored along image axis `flip_axis` (0: x, left-right; 1: y)."""
    return np.ascontiguousarray(gray[:, ::-1] if flip_axis == 0 else gray[::-1, :])
