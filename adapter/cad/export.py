"""Tessellation and file writers: binary STL, 3MF (own minimal writer: fixed ids, fixed zip
timestamps, so byte-identical from build to build) and STEP (fixed timestamp).

All lengths in mm.
"""

from __future__ import annotations

import copy
import io
import zipfile
from pathlib import Path

import numpy as np
import trimesh
from build123d import Compound, Shape
from OCP.BRep import BRep_Tool
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepTools import BRepTools
from OCP.TopAbs import TopAbs_REVERSED
from OCP.TopLoc import TopLoc_Location

from adapter.cad.step_writer import export_assembly_step
from adapter.sizing.parts import ANGULAR_TOLERANCE_RAD, CHORD_TOLERANCE_MM

STEP_TIMESTAMP = "2000-01-01T00:00:00"
"""Fixed STEP header time stamp: the writer would put the clock in, making every build differ."""
ZIP_DATE_TIME = (1980, 1, 1, 0, 0, 0)
"""Fixed zip member time (the earliest zip allows), for byte-identical 3MF files."""
_NS_3MF = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
_VERTEX_LINE = '     <vertex x="%.6f" y="%.6f" z="%.6f"/>\n'
_TRIANGLE_LINE = '     <triangle v1="%d" v2="%d" v3="%d"/>\n'


def tessellate(
    shape: Shape, chord_mm: float = CHORD_TOLERANCE_MM, angular_rad: float = ANGULAR_TOLERANCE_RAD
) -> trimesh.Trimesh:
    """Triangles of `shape` with an absolute chord error `chord_mm` (not the library's relative
    default), from a fresh copy so a cached finer or coarser triangulation is never reused."""
    s = copy.deepcopy(shape)
    BRepTools.Clean_s(s.wrapped)
    BRepMesh_IncrementalMesh(s.wrapped, chord_mm, False, angular_rad, False)
    verts, tris, offset = [], [], 0
    for face in s.faces():
        location = TopLoc_Location()
        poly = BRep_Tool.Triangulation_s(face.wrapped, location)
        if poly is None:
            raise ValueError("a face has no triangulation")
        trsf = location.Transformation()
        for i in range(1, poly.NbNodes() + 1):
            p = poly.Node(i).Transformed(trsf)
            verts.append((p.X(), p.Y(), p.Z()))
        reverse = face.wrapped.Orientation() == TopAbs_REVERSED
        for i in range(1, poly.NbTriangles() + 1):
            a, b, c = poly.Triangle(i).Get()
            tri = (a, c, b) if reverse else (a, b, c)
            tris.append(tuple(offset + k - 1 for k in tri))
        offset += poly.NbNodes()
    mesh = trimesh.Trimesh(np.array(verts), np.array(tris, dtype=np.int64), process=True)
    mesh.remove_unreferenced_vertices()
    return mesh


def transformed(mesh: trimesh.Trimesh, matrix: np.ndarray) -> trimesh.Trimesh:
    """A copy of `mesh` moved by the rigid 4x4 `matrix`."""
    out = mesh.copy()
    out.apply_transform(matrix)
    return out


def write_stl(mesh: trimesh.Trimesh, path: Path) -> None:
    """Binary STL in mm."""
    path.write_bytes(mesh.export(file_type="stl"))


def write_3mf(
    parts: list[tuple[str, trimesh.Trimesh]],
    path: Path,
    slicer_files: dict[str, str] | None = None,
) -> None:
    """A 3MF plate: one named object per part, already placed on the bed (mm), identity build
    transforms, and `slicer_files` (archive name -> text, e.g. PrusaSlicer's Metadata/ config
    files) added as they are. Written by hand so ids and timestamps are fixed."""
    out = io.StringIO()
    out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    out.write(f'<model unit="millimeter" xml:lang="en-US" xmlns="{_NS_3MF}">\n')
    out.write(' <metadata name="Application">catadioptric-adapter</metadata>\n <resources>\n')
    for i, (name, mesh) in enumerate(parts, start=1):
        out.write(f'  <object id="{i}" name="{name}" type="model">\n   <mesh>\n    <vertices>\n')
        # one %-format of the whole list: the same text as a line at a time, 5 times faster
        vertices = np.asarray(mesh.vertices, dtype=float)
        out.write((_VERTEX_LINE * len(vertices)) % tuple(vertices.ravel().tolist()))
        out.write("    </vertices>\n    <triangles>\n")
        faces = np.asarray(mesh.faces, dtype=np.int64)
        out.write((_TRIANGLE_LINE * len(faces)) % tuple(faces.ravel().tolist()))
        out.write("    </triangles>\n   </mesh>\n  </object>\n")
    out.write(" </resources>\n <build>\n")
    for i in range(1, len(parts) + 1):
        out.write(f'  <item objectid="{i}"/>\n')
    out.write(" </build>\n</model>\n")
    content_types = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" '
        'ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="model" '
        'ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>\n'
    )
    rels = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>'
        "</Relationships>\n"
    )
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for name, text in (
            ("[Content_Types].xml", content_types),
            ("_rels/.rels", rels),
            ("3D/3dmodel.model", out.getvalue()),
            *sorted((slicer_files or {}).items()),
        ):
            info = zipfile.ZipInfo(name, date_time=ZIP_DATE_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, text)
    path.write_bytes(buf.getvalue())


def shared_handle(shape: Shape) -> Shape:
    """A new build123d object on the same OCCT shape, location and label: an assembly can
    take it as a child (which sets its parent) while `shape` stays out of that assembly. A
    deep copy of the B-rep (`copy.deepcopy`) cost 30-90 ms a part for the same file."""
    out = Shape.cast(shape.wrapped)
    out.label, out.color = shape.label, shape.color
    return out


def write_step(parts: list[Shape], path: Path) -> None:
    """STEP assembly of the labelled `parts`, which are left as they were: the assembly holds
    new handles on their B-reps (`shared_handle`), not deep copies. The same bytes from any
    export in a process (`adapter.cad.step_writer`)."""
    assembly = Compound(children=[shared_handle(p) for p in parts], label="adapter")
    export_assembly_step(assembly, path, STEP_TIMESTAMP)


def read_3mf_objects(path: Path) -> dict[str, trimesh.Trimesh]:
    """Name -> mesh of each object in a 3MF written by `write_3mf` (for the checks). Raises
    ValueError for a vertex or triangle whose attributes are not numbers."""
    import xml.etree.ElementTree as ET

    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("3D/3dmodel.model"))
    ns = {"m": _NS_3MF}
    out = {}
    for obj in root.iterfind("m:resources/m:object", ns):
        # the attributes' text is turned into numbers by numpy, in one call per array
        v = np.array(
            [
                (e.get("x"), e.get("y"), e.get("z"))
                for e in obj.iterfind("m:mesh/m:vertices/m:vertex", ns)
            ],
            dtype=float,
        ).reshape(-1, 3)
        f = np.array(
            [
                (e.get("v1"), e.get("v2"), e.get("v3"))
                for e in obj.iterfind("m:mesh/m:triangles/m:triangle", ns)
            ],
            dtype=np.int64,
        ).reshape(-1, 3)
        if not np.isfinite(v).all():  # numpy reads a missing attribute as nan
            raise ValueError(f"3MF object {obj.get('name')!r}: a vertex without 3 numbers")
        out[obj.get("name")] = trimesh.Trimesh(v, f, process=True)
    return out
