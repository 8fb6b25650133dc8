"""Debossed text made cheaply: the glyphs extruded from the deboss's floor exactly to the face
and cut by OCCT's gluing, after the part's other cuts.

Cutting glyphs extruded out past a face is the dearest boolean of the build: each glyph's
curved side face is intersected with the face's plane (1.5 s of the cradle's 2 s cut). Glyph
prisms that end on the face cross no face of the part: their tops lie in it and their sides
meet it along their top edges, so a glued cut (`adapter.cad.geom.boolean`, which skips the
face/face intersections) removes them exactly. Gluing is wrong if a prism crosses a face, so
each text takes it only where the caller names the room round it as flat face with nothing
else there, its glyphs' boxes are apart, and the cut removes exactly the prisms' volume;
otherwise the plain cutters are cut. The result is the plain cut's solid (volume, faces,
genus), with the glyphs' own edges in place of computed intersection curves.

Frame: the deboss's plane (`Plane`): z = 0 the floor, +z out of the part, the face at
z = depth; the glyphs are 2D faces in its x, y (mm).
"""

from __future__ import annotations

from dataclasses import dataclass

from build123d import Face, Location, Plane, Solid, Vector, extrude
from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut

from adapter.cad.geom import boolean, one_solid
from adapter.sizing.base import CUTTER_OVERLAP_MM

ROOM_MARGIN_MM = 0.1
"""Flat face the glyphs' box must keep to the edge of the room the caller names."""
VOLUME_TOLERANCE = 1e-9
"""Relative difference allowed between the glued cut's removed volume and the prisms' (equal
by construction; OCCT's volumes agree to about 1e-12). More means a prism crossed a face,
which gluing cannot handle: the plain cut is run instead."""


@dataclass(frozen=True)
class Deboss:
    """One text: `glyphs` (faces in `plane`'s x, y), `depth_mm` deep; `place` (if any) moves
    it. `layered` says whether it may take the glued cut (`flush`) or needs the plain one
    (`cutters`)."""

    glyphs: tuple[Face, ...]
    plane: Plane
    depth_mm: float
    layered: bool
    place: Location | None = None

    def moved(self, place: Location) -> Deboss:
        """The deboss placed by `place` (after its own placement, if any)."""
        then = place if self.place is None else place * self.place
        return Deboss(self.glyphs, self.plane, self.depth_mm, self.layered, then)

    def _placed(self, amount: float) -> list[Solid]:
        out = [self.plane * extrude(g, amount=amount) for g in self.glyphs]
        return out if self.place is None else [self.place * c for c in out]

    def flush(self) -> list[Solid]:
        """The glyph prisms from the floor to the face."""
        return self._placed(self.depth_mm)

    def cutters(self) -> list[Solid]:
        """The plain cutters: the glyphs from the floor out past the face."""
        return self._placed(self.depth_mm + CUTTER_OVERLAP_MM)


def debossed(solid: Solid, texts: list[Deboss], what: str) -> Solid:
    """`solid` with `texts` cut in: the layered ones by one glued cut of their flush prisms,
    checked by volume; the others, and all if that check fails, by the plain cut."""
    fast = [t for t in texts if t.layered]
    rest = [c for t in texts if not t.layered for c in t.cutters()]
    if fast:
        prisms = [p for t in fast for p in t.flush()]
        out = boolean(BRepAlgoAPI_Cut(), solid, prisms, glue=True).solids()
        removed = solid.volume - sum(o.volume for o in out)
        if len(out) == 1 and abs(removed - sum(p.volume for p in prisms)) <= (
            VOLUME_TOLERANCE * solid.volume
        ):
            solid = out[0]
        else:
            rest += [c for t in fast for c in t.cutters()]
    if not rest:
        return solid
    return one_solid(boolean(BRepAlgoAPI_Cut(), solid, rest), what)


def _bounds(faces: list[Face]) -> tuple[float, float, float, float]:
    boxes = [f.bounding_box() for f in faces]
    return (
        min(b.min.X for b in boxes),
        min(b.min.Y for b in boxes),
        max(b.max.X for b in boxes),
        max(b.max.Y for b in boxes),
    )


def _apart(faces: list[Face]) -> bool:
    """No two glyph faces' bounding boxes overlap (prisms that touched would meet in faces
    gluing cannot sort out)."""
    boxes = [_bounds([f]) for f in faces]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                return False
    return True


def layered_deboss(
    glyphs: list[Face],
    plane: Plane,
    depth_mm: float,
    room: tuple[float, float, float, float],
) -> Deboss:
    """The deboss of the 2D `glyphs` (faces in `plane`'s x, y) `depth_mm` deep; `room` (x0, y0,
    x1, y1 in the plane) is flat face with nothing else cut or added within it. Layered (the
    glued cut) when the glyphs' boxes are apart and keep `ROOM_MARGIN_MM` inside the room."""
    m = ROOM_MARGIN_MM
    ok = bool(glyphs) and _apart(glyphs)
    if ok:
        x0, y0, x1, y1 = _bounds(glyphs)
        ok = x0 - m >= room[0] and y0 - m >= room[1] and x1 + m <= room[2] and y1 + m <= room[3]
    return Deboss(tuple(glyphs), plane, depth_mm, ok)


def room_in_plane(plane: Plane, corners: list[tuple[float, float, float]]) -> tuple:
    """(x0, y0, x1, y1): the box in `plane`'s x, y of the points `corners` (phone frame)."""
    local = [plane.to_local_coords(Vector(*c)) for c in corners]
    xs, ys = [p.X for p in local], [p.Y for p in local]
    return (min(xs), min(ys), max(xs), max(ys))
