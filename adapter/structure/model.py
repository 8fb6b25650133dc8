"""The adapter's load path as a voxel finite-element model: the cradle and both arms in the
assembled pose, the phone held fixed, the rig's own weight and a handling load at each arm tip;
each mirror's tilt and the peak stress. No build123d (meshes in, numbers out).

Model (phone frame, mm, N, MPa):
- Parts: each part's triangle mesh is voxelised on one shared grid (`adapter.structure.voxels`,
  fill fractions); a voxel's stiffness and mass scale with its fill. Each part has its own nodes,
  so parts only touch where joined: an arm's carriage is bonded to its rail (nodes merged)
  where the clamped carriage bears on it (`carriage_bonds`: the shoe and the web slot's two
  edges); elsewhere a gap narrower than a voxel stays a gap.
- Support: the phone is rigid and held fixed; the cradle is held where it bears on the phone
  (`phone_contacts`): the datum side wall the clamp screw presses the phone against, and the
  screw itself (its boss). The plates have play on the phone's faces, so they are not held.
- Loads: gravity on PLA (`printer.filament_density_g_cm3`) and on each mirror's glass (on its
  seat), and `HANDLING_LOAD_N` at each arm's tip. Each is solved for the three axis directions;
  the reported figures are upper bounds over every direction of gravity and of each tip load
  (the norm of the worst direction of each, added).
- Tilt: a rigid rotation fitted to the seat's nodes; its component about the mirror's normal
  moves nothing in the reflection (a plane mirror turned in its own plane is the same mirror),
  so the tilt is the rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import trimesh

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.sizing.parts import ArmDims, PartDims
from adapter.structure import fem
from adapter.structure.fine_regions import fine_energy_regions
from adapter.structure.voxels import MIN_CELL_MM, Grid, face_planes, fill_fractions

E_PLA_MPA = 2500.0
"""Young's modulus of printed PLA (the issue's figure; datasheets give 2.3-3.5 GPa solid, a
printed part with 100 % infill is near the low end)."""
NU_PLA = 0.35
"""Poisson's ratio of PLA (datasheets 0.33-0.36)."""
GLASS_DENSITY_G_CM3 = 2.5
"""Soda-lime float glass (mirror stock)."""
HANDLING_LOAD_N = 2.0
"""A hand touching an arm's tip (about 200 g force), in the worst direction."""
GRAVITY_M_S2 = 9.81
PITCH_MM = 3.0
"""Largest voxel edge: at 3 mm the tilts are 15-21 % below the 1.5 mm figures (converging from
below, bench/RESULTS.md) for under a third of the CPU time of 2 mm. 2.5 mm would cost 3.2-3.4 s
CPU a phone against 2.4-3.0 s at 3 mm (the Mi A2 and the S23, 21,000-23,000 elements, within
`MAX_ELEMENTS`; bench/RESULTS.md): the gate keeps 3 mm for the build's time (issue 13)."""
MAX_ELEMENTS = 24000
"""Most elements the gate models (about 105,000 unknowns): every library phone fits at
`PITCH_MM` (the largest, the S23, 19,400 elements; 1.9-2.8 s CPU, about half of it the
Cholesky factor, docs/structure.md). A larger rig is modelled at a coarser pitch, which reads
LOW (the model converges from below), so the pitch used is in the check's detail."""
PITCH_STEP = 1.25
"""Factor by which the pitch grows until a large rig fits in `MAX_ELEMENTS`."""
MIN_FILL = 0.02
"""Voxels filled less than this are dropped (a sliver of a face, no stiffness to speak of)."""
SEAT_DEPTH_VOXELS = 1.5
"""The seat region: arm nodes up to this many voxels behind the seat plane, under the glass."""
TIP_DEPTH_VOXELS = 1.0
"""The tip region: arm nodes within this many voxels of the arm body's farthest point from its
carriage (the datum pads in front of the reflecting plane left out)."""
BOND_MARGIN_MM = MIN_CELL_MM
"""Slack round a carriage-rail contact box when its nodes are picked: the grid merges planes
closer than `MIN_CELL_MM` (the fit's gap), so a contact face's nodes lie within it."""
CONTACT_DEPTH_VOXELS = 1.0
"""Cradle nodes within this many voxels of a phone contact face are held."""
RIGID_FACTOR = 1.0e4
"""How much stiffer than PLA a region made rigid by `analyse(rigid=...)` is: its own share of a
tilt falls by this factor (to round-off at the figures' three decimals), while the system stays
well conditioned for the direct solve."""
CRADLE_REGIONS = (
    "front rail",
    "back rail",
    "front rail foot",
    "back rail foot",
    "front rail box",
    "back rail box",
    "front wall rib",
    "back wall rib",
    "front plate",
    "back plate",
    "walls",
)
"""The cradle's regions of the strain-energy breakdown (`_energy_regions`)."""
REGION_GROUPS = {
    "arms": tuple(f"{n} arm" for n in CAMERA_NAMES),
    "cradle": CRADLE_REGIONS,
}
"""Names `analyse(rigid=...)` takes for several regions at once: each side of the load path."""


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in the phone frame (mm) and what it is."""

    name: str
    lo_mm: tuple[float, float, float]
    hi_mm: tuple[float, float, float]
    axes: tuple[int, ...] = (0, 1, 2)  # the displacement components held there (phone frame)

    def contains(self, p: np.ndarray, margin_mm: float = 0.0) -> np.ndarray:
        lo, hi = np.array(self.lo_mm) - margin_mm, np.array(self.hi_mm) + margin_mm
        return np.all((p >= lo) & (p <= hi), axis=1)


def phone_contacts(dims: PartDims, design: ResolvedDesign) -> list[Region]:
    """Where the cradle bears on the phone (phone frame) and what each contact holds:

    - the datum side wall's inner face and the clamp screw's boss: all three components (the
      screw clamps the phone's edge onto the wall; the clamp force, far above the loads, makes
      friction hold the wall in y and z too);
    - each datum pad's dome on the front plate and the spring tongue's dome on the back plate:
      z only (the tongue's preload keeps both in contact; a dome slides freely on the glass);
    - the end wall's inner face: y only (the phone's end stops the cradle there).

    Raises nothing; a seat without pads or tongue gives the wall and the screw alone."""
    c = dims.cradle
    s = c.bed_side
    w, hz = design.body_width_mm / 2, design.body_thickness_mm / 2
    x_datum = s * c.inner_half_x_mm
    y0 = -c.length_mm
    datum = Region(
        "datum wall",
        (min(x_datum, s * w), y0, -hz),
        (max(x_datum, s * w), c.inner_y_max_mm, hz),
    )
    r = c.clamp.screw_hole_mm / 2
    xs = sorted((-s * w, -s * (c.inner_half_x_mm + c.clamp.boss_length_mm)))
    screw = Region(
        "clamp screw",
        (xs[0], c.clamp_y_mm - r, c.clamp_z_mm - r),
        (xs[1], c.clamp_y_mm + r, c.clamp_z_mm + r),
    )
    out = [datum, screw]
    seat = c.seat
    if seat is None:
        return out
    domes = [(f"datum pad {i + 1}", p) for i, p in enumerate(seat.pads)]
    if seat.tongue is not None:
        domes.append(("spring tongue", seat.tongue.dome))
    for name, dome in domes:
        x, y, z = dome.apex_mm
        a = dome.base_radius_mm
        zs = sorted((z, z - dome.sign * dome.height_mm))
        out.append(Region(name, (x - a, y - a, zs[0]), (x + a, y + a, zs[1]), (2,)))
    out.append(
        Region(
            "end wall",
            (-w, 0.0, -hz),
            (w, c.inner_y_max_mm, hz),
            (1,),
        )
    )
    return out


def carriage_region(d: ArmDims, slider_offset_mm: float = 0.0) -> Region:
    """The carriage's box (where it is clamped to its rail) in the phone frame."""
    z0, z1 = d.z_carriage_mm
    lo = (-d.carriage_half_x_mm, d.carriage_y_mm[0], z0)
    hi = (d.carriage_half_x_mm, d.carriage_y_mm[1], z1)
    corners = np.array(
        [[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    p = (d.arm2phone(slider_offset_mm) @ corners.T).T[:, :3]
    return Region(f"{d.camera} carriage", tuple(p.min(0)), tuple(p.max(0)))


def carriage_bonds(d: ArmDims) -> list[Region]:
    """Where the clamped carriage bears on its rail (phone frame, slider offset 0): the screw
    presses the shoe onto the rail's screw-side face and so the rail's chamfers onto the web
    slot's two edges (`adapter.sizing.slider`). Those three contacts, each along the
    carriage's length, are bonded in every direction (the clamp's preload, far above the
    handling loads, holds them by friction); the head's other faces keep their fit gap. Each
    box spans its contact face and the chamfer or shoe it lies on, in K."""
    wd = d.web_dir_x
    yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
    z0, z1 = d.z_carriage_mm

    def x_band(a: float, b: float) -> tuple[float, float]:
        return min(a, b), max(a, b)

    screw_x = x_band(-wd * d.rail_half_x_mm, -wd * d.cavity_half_x_mm)
    if d.shoe is not None:
        half = d.shoe.half_width_mm
        zs = (d.clamp_z_mm + d.shoe.y_open_mm, d.clamp_z_mm + d.shoe.y_root_mm)
    else:  # the screw's tip on the rail's face
        half = d.clamp.screw_hole_mm / 2
        zs = (d.clamp_z_mm - half, d.clamp_z_mm + half)
    boxes = [("shoe", screw_x, (yc - half, yc + half), zs)]
    # the slot's edges land on the chamfers, between the web's face and the head's side
    chamfer_x = x_band(wd * (d.rail_half_x_mm - d.rail_chamfer_mm), wd * d.cavity_half_x_mm)
    for side, sy in (("low", -1.0), ("high", 1.0)):
        ys = sorted((yc + sy * d.web_half_y_mm, yc + sy * d.rail_half_x_mm))
        boxes.append((f"slot edge {side}", chamfer_x, tuple(ys), (z0, z1)))
    out = []
    for name, xs, ys, zs_ in boxes:
        corners = np.array([[x, y, z, 1.0] for x in xs for y in ys for z in zs_])
        p = (d.arm2phone(0.0) @ corners.T).T[:, :3]
        out.append(Region(f"{d.camera} {name}", tuple(p.min(0)), tuple(p.max(0))))
    return out


@dataclass(frozen=True)
class MirrorStructure:
    camera: str
    tilt_deg: float  # worst: gravity in any direction plus both tip loads in any direction
    gravity_tilt_deg: float  # the rig's own weight alone, worst direction
    seat_nodes: int


@dataclass(frozen=True)
class StructureResult:
    mirrors: dict[str, MirrorStructure]
    peak_stress_mpa: float
    peak_stress_at_mm: tuple[float, float, float]
    pitch_mm: float
    elements: int
    dofs: int
    dropped_mm3: float  # volume in voxels not joined to the phone
    mass_g: float
    seconds: float
    energy_share: dict[str, float] = field(default_factory=dict)  # region -> share of the work


def _node_keys(ijk: np.ndarray, shape: tuple[int, int, int]) -> np.ndarray:
    corners = ijk[:, None, :] + fem.CORNERS
    return (corners[..., 0] * (shape[1] + 1) + corners[..., 1]) * (shape[2] + 1) + corners[..., 2]


def _worst(rot: np.ndarray) -> float:
    """Largest |rot @ d| over unit vectors d: the largest singular value of a 3x3."""
    return float(np.linalg.svd(rot, compute_uv=False)[0])


def analyse(
    meshes: dict[str, trimesh.Trimesh],
    dims: PartDims,
    design: ResolvedDesign,
    mirror2phone: dict[str, np.ndarray],
    pitch_mm: float = PITCH_MM,
    contacts: list[Region] | None = None,
    handling_load_n: float = HANDLING_LOAD_N,
    max_elements: int = MAX_ELEMENTS,
    rigid: tuple[str, ...] = (),
    reference_solve: bool = False,
    fine: bool = False,
) -> StructureResult:
    """The structural model of the cradle and both arms placed by `meshes` (phone frame, at the
    slider offset the carriages are bonded at: 0). `mirror2phone` is each reflecting plane's
    pose read back off the built arm. `contacts` overrides `phone_contacts` and
    `handling_load_n` the tip load, `max_elements` the size cap (seams for tests and studies).
    `rigid` names regions of the strain-energy breakdown ("front arm", "back rail foot", ...;
    or a group of `REGION_GROUPS`: "arms", "cradle") made `RIGID_FACTOR` times stiffer, a
    diagnostic: with the arms rigid the tilt is the cradle side's own, and the other way round.
    Their mass is unchanged. `reference_solve` solves with SuperLU's plain LU instead of the
    nested-dissection Cholesky (`fem.solve`; the bench compares the two). `fine` splits the
    rails and arms of the strain-energy breakdown into their pieces
    (`adapter.structure.fine_regions`), a diagnostic. Raises ValueError if an arm is not
    joined to the phone at all, or for a name in `rigid` that is no region."""
    import time

    t0 = time.perf_counter()
    made_rigid = _rigid_regions(rigid)
    parts = ("cradle", *(f"arm_{n}" for n in CAMERA_NAMES))
    grid, fills, pitch_mm = _voxelise(meshes, parts, pitch_mm, max_elements)
    n_grid = int(np.prod(np.array(grid.shape) + 1))
    ijk, fill, part_of, keys = [], [], [], []
    cradle_keys = np.zeros(0, np.int64)
    for p, name in enumerate(parts):
        f = fills[p]
        idx = np.argwhere(f > MIN_FILL)
        k = _node_keys(idx, grid.shape)
        if p == 0:
            cradle_keys = np.unique(k)
            glob = k.copy()
        else:
            d = dims.arms[name[4:]]
            pos = _key_to_mm(k, grid)
            flat = pos.reshape(-1, 3)
            bond = np.zeros(len(flat), bool)
            for region in carriage_bonds(d):
                bond |= region.contains(flat, BOND_MARGIN_MM)
            bond = bond.reshape(k.shape)
            bond &= np.isin(k, cradle_keys)
            glob = np.where(bond, k, k + p * n_grid)
        ijk.append(idx)
        fill.append(f[tuple(idx.T)])
        part_of.append(np.full(len(idx), p))
        keys.append(glob)
    ijk, fill, part_of = np.concatenate(ijk), np.concatenate(fill), np.concatenate(part_of)
    uk, inv = np.unique(np.concatenate(keys).ravel(), return_inverse=True)
    elements = inv.reshape(-1, 8)
    nodes = _key_to_mm(uk % n_grid, grid)
    node_part = uk // n_grid  # 0 for the cradle's nodes (and bonded arm nodes)
    sizes, kind = np.unique(np.round(grid.sizes_mm(ijk), 9), axis=0, return_inverse=True)

    held_axes = np.zeros((len(nodes), 3), bool)
    for region in contacts if contacts is not None else phone_contacts(dims, design):
        on = (node_part == 0) & region.contains(nodes, CONTACT_DEPTH_VOXELS * pitch_mm)
        held_axes[np.ix_(on, list(region.axes))] = True
    held = held_axes.any(axis=1)
    mesh = fem.VoxelMesh(nodes, elements, fill, kind.ravel(), sizes)
    joined = fem.connected_to(mesh, np.flatnonzero(held))
    dropped = float(mesh.volumes_mm3()[~joined].sum())
    for p, name in enumerate(parts[1:], start=1):
        if not joined[part_of == p].any():
            raise ValueError(f"{name} is not joined to the phone (no load path)")
    mesh = mesh.subset(joined)
    part_of = part_of[joined]
    used = np.unique(mesh.elements)

    # loads: 3 gravity cases, then 3 per arm tip
    n_dof = 3 * len(nodes)
    loads = np.zeros((n_dof, 3 + 3 * len(CAMERA_NAMES)))
    rho = design.printer.filament_density_g_cm3 * 1e-6  # kg/mm^3
    weight = mesh.volumes_mm3() * rho * GRAVITY_M_S2
    node_weight = np.bincount(mesh.elements.ravel(), np.repeat(weight / 8, 8), len(nodes))
    mass_g = float(weight.sum() / GRAVITY_M_S2 * 1e3)
    seats = {}
    for i, cam in enumerate(CAMERA_NAMES):
        p = 1 + i
        arm_nodes = np.unique(mesh.elements[part_of == p])
        d = dims.arms[cam]
        pose = mirror2phone[cam]
        rel = (nodes[arm_nodes] - pose[:3, 3]) @ pose[:3, :3]  # (u, v, n) from the plane
        seat_n = -d.reflect_offset_mm
        half = design.mirrors[cam].side_mm / 2
        on_seat = (
            (np.abs(rel[:, 0]) <= half)
            & (np.abs(rel[:, 1]) <= half)
            & (rel[:, 2] <= seat_n + 0.5 * pitch_mm)
            & (rel[:, 2] >= seat_n - SEAT_DEPTH_VOXELS * pitch_mm)
        )
        seat = arm_nodes[on_seat]
        if len(seat) < 3:
            raise ValueError(f"arm_{cam}: no seat nodes found under the glass")
        seats[cam] = seat
        m = design.mirrors[cam]
        glass_n = m.side_mm**2 * m.thickness_mm * GLASS_DENSITY_G_CM3 * 1e-6 * GRAVITY_M_S2
        mass_g += glass_n / GRAVITY_M_S2 * 1e3
        np.add.at(node_weight, seat, glass_n / len(seat))
        centre = np.array(carriage_region(d).lo_mm) + np.array(carriage_region(d).hi_mm)
        # the hand holds the arm's body: not the datum pads, the thin tabs over the glass's
        # face (in front of the reflecting plane), which a point load there would tear off
        body = rel[:, 2] <= 0.0
        dist = np.linalg.norm(nodes[arm_nodes] - centre / 2, axis=1)
        tip = arm_nodes[body & (dist >= dist[body].max() - TIP_DEPTH_VOXELS * pitch_mm)]
        for axis in range(3):
            loads[3 * tip + axis, 3 + 3 * i + axis] = handling_load_n / len(tip)
    for axis in range(3):
        loads[3 * np.arange(len(nodes)) + axis, axis] = node_weight

    names = _energy_regions(mesh.element_centres_mm(), part_of, dims)
    stiff_mesh = _made_rigid(mesh, names, made_rigid)
    k = fem.stiffness(stiff_mesh, E_PLA_MPA, NU_PLA)
    keep = np.zeros(len(nodes), bool)
    keep[used] = True
    # nodes of dropped pieces carry no stiffness: hold them so the system stays regular
    fixed = held_axes.copy()
    fixed[~keep] = True
    # a rigid region multiplies the condition number by RIGID_FACTOR, past what a float32
    # factor refines: double precision at once there
    u = fem.solve(
        k,
        loads,
        fixed_dofs=np.flatnonzero(fixed.ravel()),
        nodes_mm=None if reference_solve else nodes,
        single_precision=not made_rigid,
    )

    mirrors = {}
    for cam in CAMERA_NAMES:
        seat = seats[cam]
        normal = mirror2phone[cam][:3, 2]
        rot = np.array(
            [
                fem.rotation_fit(nodes[seat], u[:, c].reshape(-1, 3)[seat])
                for c in range(loads.shape[1])
            ]
        ).T  # (3, cases)
        rot -= np.outer(normal, normal @ rot)
        grav = _worst(rot[:, :3])
        tips = sum(_worst(rot[:, 3 + 3 * i : 6 + 3 * i]) for i in range(len(CAMERA_NAMES)))
        mirrors[cam] = MirrorStructure(
            cam, math.degrees(grav + tips), math.degrees(grav), int(len(seat))
        )
    per_case = fem.strain_energy(stiff_mesh, u, E_PLA_MPA, NU_PLA)
    energy = per_case[:, 3:].sum(axis=1)
    if not energy.any():  # no handling load: the weight's
        energy = per_case[:, :3].sum(axis=1)
    if fine:
        names = fine_energy_regions(mesh.element_centres_mm(), names, dims)
    share = {}
    for name in dict.fromkeys(names):
        share[name] = float(energy[names == name].sum() / max(energy.sum(), 1e-300))
    vm = fem.von_mises_mpa(mesh, u, E_PLA_MPA, NU_PLA)
    groups = [vm[:, 3 * g : 3 * g + 3] for g in range(1 + len(CAMERA_NAMES))]
    bound = sum(np.sqrt((v**2).sum(axis=1)) for v in groups)
    worst = int(np.argmax(bound))
    return StructureResult(
        mirrors,
        float(bound[worst]),
        tuple(float(x) for x in mesh.element_centres_mm()[worst]),
        pitch_mm,
        int(len(mesh.elements)),
        int(3 * len(used)),
        dropped,
        mass_g,
        time.perf_counter() - t0,
        dict(sorted(share.items(), key=lambda kv: -kv[1])),
    )


def _rigid_regions(rigid: tuple[str, ...]) -> frozenset[str]:
    """The regions `rigid` names, its groups expanded. Raises ValueError for a name that is
    neither a region of the strain-energy breakdown nor a group of `REGION_GROUPS`."""
    known = set(CRADLE_REGIONS) | set(REGION_GROUPS["arms"])
    out: set[str] = set()
    for name in rigid:
        if name not in known and name not in REGION_GROUPS:
            raise ValueError(
                f"rigid: no region {name!r} (regions: {', '.join(sorted(known))}; "
                f"groups: {', '.join(REGION_GROUPS)})"
            )
        out.update(REGION_GROUPS.get(name, (name,)))
    return frozenset(out)


def _made_rigid(mesh: fem.VoxelMesh, names: np.ndarray, rigid: frozenset[str]) -> fem.VoxelMesh:
    """`mesh` with the elements of the regions in `rigid` `RIGID_FACTOR` times stiffer (for the
    stiffness only: the mass is the volume's, `mesh.scale` unchanged where it is used)."""
    if not rigid:
        return mesh
    scale = np.where(np.isin(names, list(rigid)), RIGID_FACTOR, 1.0) * mesh.scale
    return fem.VoxelMesh(mesh.nodes_mm, mesh.elements, scale, mesh.kind, mesh.sizes_mm)


def _energy_regions(centres: np.ndarray, part_of: np.ndarray, dims: PartDims) -> np.ndarray:
    """Each element's region for the strain-energy breakdown: each arm; on the cradle, each
    rail's foot, each rail's box (`rail_boxes`, less its foot), each wall rib (less the box's
    cap), each rail (the rest beyond its plate's outer face), each plate (between the cavity and
    its outer face, and its doubler) and the walls (the rest)."""
    c = dims.cradle
    z = centres[:, 2]
    out = np.full(len(centres), "walls", dtype=object)
    out[z > c.inner_half_z_mm] = "front plate"
    out[z < -c.inner_half_z_mm] = "back plate"
    out[z > c.plate_z_mm[1]] = "front rail"
    out[z < c.plate_z_mm[0]] = "back rail"
    for doubler in c.plate_doublers:  # part of its plate
        b = doubler.bounds()
        out[Region("doubler", b.lo, b.hi).contains(centres)] = f"{doubler.camera} plate"
    for r in c.wall_ribs:
        b = r.bounds()
        out[Region("rib", b.lo, b.hi).contains(centres)] = f"{r.camera} wall rib"
    for b in c.rail_boxes:
        side = "front" if b.lo[2] + b.hi[2] > 0 else "back"
        out[Region("box", b.lo, b.hi).contains(centres)] = f"{side} rail box"
    for foot in c.rail_feet:
        inside = Region("foot", foot.lo, foot.hi).contains(centres)
        side = "front" if foot.lo[2] + foot.hi[2] > 0 else "back"
        out[inside] = f"{side} rail foot"
    for p, cam in enumerate(CAMERA_NAMES, start=1):
        out[part_of == p] = f"{cam} arm"
    return out


def _voxelise(
    meshes: dict[str, trimesh.Trimesh], parts: tuple[str, ...], pitch_mm: float, most: int
) -> tuple[Grid, list[np.ndarray], float]:
    """The shared grid and each part's fill, at `pitch_mm` or, for a rig too large to model
    within `most` elements at that pitch, the first coarser pitch (steps of `PITCH_STEP`) that
    is; and the pitch used."""
    bounds = np.array([meshes[n].bounds for n in parts])
    planes = [face_planes(meshes[n]) for n in parts]
    box = np.array([bounds[:, 0].min(0), bounds[:, 1].max(0)])
    axis_planes = tuple(np.concatenate([pl[a] for pl in planes]) for a in range(3))
    while True:
        grid = Grid.around(box, pitch_mm, axis_planes)
        fills = [fill_fractions(meshes[n].vertices, meshes[n].faces, grid) for n in parts]
        if sum(int((f > MIN_FILL).sum()) for f in fills) <= most:
            return grid, fills, pitch_mm
        pitch_mm *= PITCH_STEP


def _key_to_mm(keys: np.ndarray, grid: Grid) -> np.ndarray:
    nz1 = grid.shape[2] + 1
    ny1 = grid.shape[1] + 1
    i, rest = np.divmod(keys, ny1 * nz1)
    j, k = np.divmod(rest, nz1)
    xs, ys, zs = grid.axes_mm
    return np.stack([xs[i], ys[j], zs[k]], axis=-1)
