"""The label's cutter (sizes in `adapter.sizing.label`): bold text debossed into the tripod
web's inner face, the top face of the cradle as it prints."""

from __future__ import annotations

from build123d import FontStyle, Plane, Pos, Text

from adapter.cad.deboss import Deboss, layered_deboss, room_in_plane
from adapter.cad.geom import native_stderr_silenced
from adapter.sizing.label import LABEL_LINE_PITCH, LabelDims


def label_texts(lab: LabelDims) -> list:
    """The label's lines as 2D text in its face's plane coordinates (y along the face, up = z),
    centred on the label's centre. If the kernel's glyphs come out wider than the label's box
    (the sizing's advance is an estimate), only the digest (the last line) is kept."""
    y0, z0, y1, z1 = lab.box_mm
    room = z1 - z0 if lab.along_z else y1 - y0
    lines = lab.lines
    with native_stderr_silenced():  # fontconfig starts on the first text
        texts = [Text(t, font_size=lab.font_mm, font_style=FontStyle.BOLD) for t in lines]
        if max(t.bounding_box().size.X for t in texts) > room:
            lines = (lines[-1].split()[-1],)
            texts = [Text(lines[0], font_size=lab.font_mm, font_style=FontStyle.BOLD)]
    pitch = lab.font_mm * LABEL_LINE_PITCH
    return [Pos(0, ((len(texts) - 1) / 2 - i) * pitch) * t for i, t in enumerate(texts)]


def label_plane(lab: LabelDims) -> Plane:
    """The label's plane at the deboss's floor: x the reading direction as seen from outside
    (along the face, or up it), normal out of the web."""
    out = -lab.into_x
    return Plane(
        origin=(lab.face_x_mm + lab.into_x * lab.depth_mm, *lab.centre_mm),
        x_dir=(0, 0, 1) if lab.along_z else (0, -out, 0),
        z_dir=(out, 0, 0),
    )


def label_deboss(lab: LabelDims) -> Deboss:
    """The label as a deboss (`adapter.cad.deboss`), layered where its glyphs keep inside
    the label's box (flat face, clear of the foot, plate and rail web by the sizing's
    margin)."""
    plane = label_plane(lab)
    y0, z0, y1, z1 = lab.box_mm
    x = lab.face_x_mm
    room = room_in_plane(plane, [(x, y0, z0), (x, y1, z1)])
    glyphs = [f for t in label_texts(lab) for f in t.faces()]
    return layered_deboss(glyphs, plane, lab.depth_mm, room)
