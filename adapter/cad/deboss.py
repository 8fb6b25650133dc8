"""Debossed text made cheaply: the glyphs' pocket as a plain box cut with the part's other
cutters, and the plastic round the glyphs put back as a layer glued into it.

Cutting extruded glyphs into a face is the dearest boolean of the build (each glyph's curved
side face is intersected with the face's plane: 1.5 s of the cradle's 2 s cut). The layer is
the same material made without that: the room round the glyphs, a rectangle on the face with
the glyphs' outlines as holes (and their islands, the inside of an "o", as faces of their
own), extruded from the deboss's floor to the face. Its faces only touch the pocket's (floor,
walls, the face's plane), so OCCT's gluing fuses it without intersecting faces
(`adapter.cad.geom.boolean`). The result is the cut of the glyphs (volume, faces, genus).

Frame: the deboss's plane (`Plane`): z = 0 the floor, +z out of the part, the face at
z = depth; the glyphs are 2D faces in its x, y (mm).
"""

from __future__ import annotations

from dataclasses import dataclass

from build123d import Align, Box, Face, Location, Plane, Pos, Solid, Vector, Wire, extrude
from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse

from adapter.cad.geom import boolean, one_solid
from adapter.sizing.base import CUTTER_OVERLAP_MM

LAYER_MARGIN_MM = 0.1
"""The layer's rectangle reaches this far past the glyphs' bounding box: the pocket's walls
stay clear of every glyph (a wall touching a glyph would be a coinciding face of another
kind). Must stay inside the flat face the caller names (`room`)."""


GLUE_VOLUME_TOLERANCE = 1e-9
"""Relative difference allowed between a glued fuse's volume and the sum of its pieces' (the
pieces only touch, so the sum is exact; OCCT's volumes agree to about 1e-12). More means a
piece crossed a face, which gluing cannot handle: the plain booleans are run instead."""


@dataclass(frozen=True)
class Deboss:
    """`pocket` goes with the part's cutters and `layers` are glued in after the cut; or the
    plain way, `cutters()` (the glyphs extruded from the floor out past the face) are cut.
    The glyphs are faces in `plane`'s x, y; `place` (if any) moves all of it."""

    pocket: Solid
    layers: tuple[Solid, ...]
    glyphs: tuple[Face, ...]
    plane: Plane
    depth_mm: float
    place: Location | None = None

    def moved(self, place: Location) -> Deboss:
        """The deboss placed by `place` (after its own placement, if any)."""
        return Deboss(
            place * self.pocket,
            tuple(place * s for s in self.layers),
            self.glyphs,
            self.plane,
            self.depth_mm,
            place if self.place is None else place * self.place,
        )

    def cutters(self) -> list[Solid]:
        """The plain cutters (made only when the layered form fails: 0.25 s of extrusions)."""
        out = plain_cutters(list(self.glyphs), self.plane, self.depth_mm)
        return out if self.place is None else [self.place * c for c in out]


def glue_all(base: Solid, pieces: list[Solid], what: str) -> Solid | None:
    """`base` and `pieces` that only touch it (faces on its faces, none crossing one) fused by
    gluing (`adapter.cad.geom.boolean`); None if the result is not one solid of the pieces'
    summed volume (a piece crossed a face): the caller then runs the plain booleans."""
    if not pieces:
        return base
    try:
        out = one_solid(boolean(BRepAlgoAPI_Fuse(), base, pieces, glue=True), what)
    except ValueError:
        return None
    total = base.volume + sum(p.volume for p in pieces)
    return out if abs(out.volume - total) <= GLUE_VOLUME_TOLERANCE * total else None


def _bounds(faces: list[Face]) -> tuple[float, float, float, float]:
    boxes = [f.bounding_box() for f in faces]
    return (
        min(b.min.X for b in boxes),
        min(b.min.Y for b in boxes),
        max(b.max.X for b in boxes),
        max(b.max.Y for b in boxes),
    )


def _apart(faces: list[Face]) -> bool:
    """No two glyph faces' bounding boxes overlap (so their outlines can be holes of one
    face). Kerned glyphs whose boxes overlap take the plain cut."""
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
) -> Deboss | None:
    """The deboss of the 2D `glyphs` (faces in `plane`'s x, y) `depth_mm` deep, as a pocket
    and its layers; `room` (x0, y0, x1, y1 in the plane) is flat face with nothing else cut
    or added within it, which the layer's rectangle must stay inside. None where the layered
    form does not apply (glyph boxes that overlap, no room for the margin): the caller cuts
    the glyphs plainly (`plain_cutters`)."""
    if not glyphs or not _apart(glyphs):
        return None
    m = LAYER_MARGIN_MM
    x0, y0, x1, y1 = _bounds(glyphs)
    x0, y0, x1, y1 = x0 - m, y0 - m, x1 + m, y1 + m
    if x0 < room[0] or y0 < room[1] or x1 > room[2] or y1 > room[3]:
        return None
    rim = Wire.make_polygon([(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)], close=True)
    faces = [Face(rim, [g.outer_wire() for g in glyphs])]
    faces += [Face(w) for g in glyphs for w in g.inner_wires()]  # the islands
    # build123d's `extrude` would clean and copy each layer (0.2 s): the glue's clean does it
    layers = tuple(Solid.extrude(plane * f, plane.z_dir * depth_mm) for f in faces)
    height = depth_mm + CUTTER_OVERLAP_MM
    block = Box(x1 - x0, y1 - y0, height, align=(Align.CENTER, Align.CENTER, Align.MIN))
    pocket = plane * Pos((x0 + x1) / 2, (y0 + y1) / 2, 0.0) * block
    return Deboss(pocket, layers, tuple(glyphs), plane, depth_mm)


def room_in_plane(plane: Plane, corners: list[tuple[float, float, float]]) -> tuple:
    """(x0, y0, x1, y1): the box in `plane`'s x, y of the points `corners` (phone frame)."""
    local = [plane.to_local_coords(Vector(*c)) for c in corners]
    xs, ys = [p.X for p in local], [p.Y for p in local]
    return (min(xs), min(ys), max(xs), max(ys))


def plain_cutters(glyphs: list[Face], plane: Plane, depth_mm: float) -> list[Solid]:
    """The glyphs extruded from the floor out past the face: the plain deboss cutters."""
    return [plane * extrude(g, amount=depth_mm + CUTTER_OVERLAP_MM) for g in glyphs]
