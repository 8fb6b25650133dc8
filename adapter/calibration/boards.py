"""Calibration boards: the `--board` spec, the board's corners in its own frame and detection.

Specs:
- `chessboard:COLSxROWS:SQUARE_MM`: COLS x ROWS inner corners (the paper's board), squares of
  SQUARE_MM. A chessboard decodes the same mirrored, so a wrong flip shows only as a bad fit.
- `charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICT`: COLS x ROWS squares, ArUco markers of MARKER_MM
  from dictionary DICT (for example DICT_5X5_100 or 5X5_100). Markers decode only the right
  way round, so a wrong flip is detected (`detect` tries the other flip and says so).

Corners are in mm in the board frame (z = 0, x along the columns, y along the rows).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from adapter.errors import ProfileError

DEFAULT_BOARD = "chessboard:9x6:40"
"""The simulator's and calibrate's default: 9 x 6 inner corners of 40 mm (a 400 x 280 mm board
printed on A3 and mounted flat fits the common view of the paper's rig from about 1 m)."""

MIN_CORNERS = 6
"""Fewest corners of one view worth using (a homography needs 4; 6 leave a check)."""

BOARD_MARGIN_SQUARES = 0.5
"""White margin around the outer squares, in squares (the detectors need a light border)."""

FIND_MAX_SIDE_PX = 1600
"""The board is found on a copy downscaled to at most this many pixels along its longer side
(the chessboard detector's exhaustive search takes tens of seconds on a 20 Mpx image), then its
corners are refined at full size (`refine_corners`), as OpenCV's documentation recommends."""

SUBPIX_WINDOW_FRACTION = 0.3
"""Half-size of `cornerSubPix`'s window as a fraction of the nearest corner spacing: large
enough to average many edge pixels, small enough to keep the neighbouring corners' edges out
(their gradients are not orthogonal to the lines through this corner and would pull it)."""

SUBPIX_MIN_HALF_PX = 2
"""Smallest half-size of the refinement window (a 5 x 5 window; below it there is no edge)."""

SUBPIX_TERMINATION = (100, 1e-4)
"""Iterations and the shift (px) at which `cornerSubPix` stops."""


@dataclass(frozen=True)
class BoardSpec:
    """A parsed `--board` spec (see the module docstring)."""

    kind: str
    cols: int
    rows: int
    square_mm: float
    marker_mm: float = 0.0
    dictionary: str = ""

    @property
    def text(self) -> str:
        size = f"{self.cols}x{self.rows}:{self.square_mm:g}"
        if self.kind == "chessboard":
            return f"chessboard:{size}"
        return f"charuco:{size}:{self.marker_mm:g}:{self.dictionary}"

    @property
    def squares(self) -> tuple[int, int]:
        """Squares along x and y."""
        if self.kind == "chessboard":
            return self.cols + 1, self.rows + 1
        return self.cols, self.rows

    def object_points(self) -> np.ndarray:
        """(N, 3) corners in the board frame, in detection order (charuco: by corner id)."""
        nx, ny = (
            (self.cols, self.rows) if self.kind == "chessboard" else (self.cols - 1, self.rows - 1)
        )
        xs, ys = np.meshgrid(np.arange(1, nx + 1), np.arange(1, ny + 1))
        pts = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1) * self.square_mm
        return pts

    def extent_mm(self) -> tuple[float, float]:
        """Board size with its margin (mm, along x and y)."""
        sx, sy = self.squares
        return (
            (sx + 2 * BOARD_MARGIN_SQUARES) * self.square_mm,
            (sy + 2 * BOARD_MARGIN_SQUARES) * self.square_mm,
        )

    def outline_mm(self) -> np.ndarray:
        """(4, 3) corners of the board with its margin, board frame."""
        m = BOARD_MARGIN_SQUARES * self.square_mm
        sx, sy = self.squares
        x0, y0, x1, y1 = -m, -m, sx * self.square_mm + m, sy * self.square_mm + m
        return np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], float)


_DIMS = re.compile(r"^(\d+)x(\d+)$")


def _bad(spec: str, rule: str) -> ProfileError:
    return ProfileError.single("--board", "", f"{spec!r}: {rule}")


def _positive(spec: str, text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _bad(spec, f"{what} {text!r} is not a number") from None
    if not (np.isfinite(value) and value > 0):
        raise _bad(spec, f"{what} must be a positive number of mm")
    return value


def parse_board(spec: str) -> BoardSpec:
    """Parse a `--board` spec. Raises ProfileError (one line, exit 2) naming what is wrong."""
    parts = spec.strip().split(":")
    kind = parts[0].lower()
    shapes = {
        "chessboard": "chessboard:COLSxROWS:SQUARE_MM",
        "charuco": "charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICT",
    }
    if kind not in shapes:
        raise _bad(
            spec, f"unknown board kind {parts[0]!r}; expected {' or '.join(shapes.values())}"
        )
    want = 3 if kind == "chessboard" else 5
    if len(parts) != want:
        raise _bad(spec, f"expected {shapes[kind]}")
    m = _DIMS.match(parts[1].lower())
    if not m:
        raise _bad(spec, f"size {parts[1]!r} must be COLSxROWS, for example 9x6")
    cols, rows = int(m.group(1)), int(m.group(2))
    low = 2 if kind == "chessboard" else 3
    if cols < low or rows < low or cols * rows > 10000:
        raise _bad(spec, f"{cols}x{rows}: need at least {low}x{low} and at most 10000 in all")
    square = _positive(spec, parts[2], "SQUARE_MM")
    if kind == "chessboard":
        return BoardSpec(kind, cols, rows, square)
    marker = _positive(spec, parts[3], "MARKER_MM")
    if marker >= square:
        raise _bad(spec, "MARKER_MM must be smaller than SQUARE_MM")
    name = parts[4].upper()
    name = name if name.startswith("DICT_") else "DICT_" + name
    import cv2

    if not hasattr(cv2.aruco, name):
        raise _bad(spec, f"unknown ArUco dictionary {parts[4]!r} (for example DICT_5X5_100)")
    board = BoardSpec(kind, cols, rows, square, marker, name)
    needed = (cols * rows) // 2 + 1
    size = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, name)).bytesList.shape[0]
    if size < needed:
        raise _bad(spec, f"{name} has {size} markers; a {cols}x{rows} board needs {needed}")
    return board


def charuco_board(board: BoardSpec):
    """The OpenCV CharucoBoard of a charuco spec."""
    import cv2

    dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, board.dictionary))
    return cv2.aruco.CharucoBoard(
        (board.cols, board.rows), board.square_mm, board.marker_mm, dictionary
    )


def pattern_image(board: BoardSpec, px_per_mm: float) -> np.ndarray:
    """The board's printed pattern with its margin (uint8, row 0 at board y = -margin)."""

    w_mm, h_mm = board.extent_mm()
    w, h = int(round(w_mm * px_per_mm)), int(round(h_mm * px_per_mm))
    margin = int(round(BOARD_MARGIN_SQUARES * board.square_mm * px_per_mm))
    if board.kind == "charuco":
        return charuco_board(board).generateImage((w, h), marginSize=margin, borderBits=1)
    margin_mm = BOARD_MARGIN_SQUARES * board.square_mm
    # square index of each texel's centre, per column and per row (the board is separable)
    bx = np.floor(((np.arange(w) + 0.5) / px_per_mm - margin_mm) / board.square_mm)[None, :]
    by = np.floor(((np.arange(h) + 0.5) / px_per_mm - margin_mm) / board.square_mm)[:, None]
    sx, sy = board.squares
    inside = (bx >= 0) & (by >= 0) & (bx < sx) & (by < sy)
    return np.where(inside & ((bx + by) % 2 == 0), 0, 255).astype(np.uint8)


@dataclass(frozen=True)
class Detection:
    """One view's corners: pixels (N, 2) of the image as given, the board corners (N, 3, mm) they
    match, and the corner ids (indices into `BoardSpec.object_points`)."""

    image_px: np.ndarray
    object_mm: np.ndarray
    ids: np.ndarray
    two_orders: bool = False
    """True for a chessboard: its corners may come back in either of two orders."""


def detect(board: BoardSpec, gray: np.ndarray, *, refine: bool = True) -> Detection | None:
    """Find the board in a grey image (uint8, already flipped to the proper view); None if it
    is not there (fewer than `MIN_CORNERS` corners). Found on a copy at most
    `FIND_MAX_SIDE_PX` along its longer side, refined at full size (`refine_corners`; `refine`
    False keeps the detector's own corners, for comparison)."""
    import cv2

    obj = board.object_points()
    factor = min(1.0, FIND_MAX_SIDE_PX / max(gray.shape))
    small = gray if factor == 1.0 else cv2.resize(gray, None, fx=factor, fy=factor,
                                                 interpolation=cv2.INTER_AREA)  # fmt: skip
    if board.kind == "chessboard":
        flags = cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_EXHAUSTIVE | cv2.CALIB_CB_ACCURACY
        ok, corners = cv2.findChessboardCornersSB(small, (board.cols, board.rows), flags=flags)
        if not ok:
            return None
        ids = np.arange(len(obj))
    else:
        detector = cv2.aruco.CharucoDetector(charuco_board(board))
        corners, found, _, _ = detector.detectBoard(small)
        if found is None or len(found) < MIN_CORNERS:
            return None
        ids = found.ravel().astype(int)
    # pixel centres: small pixel i covers full pixels [i / factor, (i + 1) / factor)
    px = (corners.reshape(-1, 2).astype(float) + 0.5) / factor - 0.5
    if refine:
        px = refine_corners(gray, px, window_fraction(board))
    return Detection(px, obj[ids], ids, two_orders=board.kind == "chessboard")


def window_fraction(board: BoardSpec) -> float:
    """`SUBPIX_WINDOW_FRACTION`, or less on a charuco board, whose markers come within
    (square - marker) / 2 of each corner (their edges would pull it)."""
    if board.kind == "chessboard":
        return SUBPIX_WINDOW_FRACTION
    return min(
        SUBPIX_WINDOW_FRACTION, 0.8 * (board.square_mm - board.marker_mm) / 2 / board.square_mm
    )


def refine_corners(gray: np.ndarray, px: np.ndarray, fraction: float) -> np.ndarray:
    """Corners (N, 2, px) refined by `cornerSubPix` in a window of `fraction` times the nearest
    corner spacing (at least `SUBPIX_MIN_HALF_PX`). Its model (every edge pixel's gradient is
    orthogonal to the line from the corner) holds exactly for a chessboard's straight edges
    seen under any perspective, so it has no bias there; the chessboard detector's own estimate
    is pulled outward by about 0.1 % of the board's size (0.1 deg of the virtual axes' angle on
    the paper's rig)."""
    import cv2

    gaps = np.linalg.norm(px[:, None] - px[None], axis=2)
    np.fill_diagonal(gaps, np.inf)
    half = max(SUBPIX_MIN_HALF_PX, int(fraction * float(gaps.min(axis=1).min())))
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, *SUBPIX_TERMINATION)
    out = cv2.cornerSubPix(
        gray, np.ascontiguousarray(px, np.float32).reshape(-1, 1, 2), (half, half), (-1, -1),
        criteria,
    )  # fmt: skip
    return out.reshape(-1, 2).astype(float)


def markers_found(board: BoardSpec, gray: np.ndarray) -> int:
    """How many ArUco markers of a charuco board decode in `gray` (0 for a chessboard)."""
    if board.kind != "charuco":
        return 0
    import cv2

    dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, board.dictionary))
    _, ids, _ = cv2.aruco.ArucoDetector(dictionary).detectMarkers(gray)
    return 0 if ids is None else len(ids)
