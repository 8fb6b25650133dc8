"""Optics of the front/back mirror stereo adapter. Pure numpy (matplotlib for plots only);
never imports build123d or the `adapter` package. Lengths in mm (scene distances in m where
named `_m`), angles in degrees at every public function; radians only inside.

Modules: `paper` (the paper's closed forms), `reflection` (reflection helpers), `rig` (poses:
CameraPose, MirrorPose, Occluder, Rig), `layout` (beta/b_m/l_m to poses; the paper's idealised
rig), `views` (virtual cameras, usable views as half-spaces), `common` (the stereo frame and
d_min by exact geometry), `metrics`, `model` (`evaluate(rig)`: every number for one rig),
`batch` (d_min for many layouts at once), `optimize` (design search, sensitivity, beta sweep),
`plots` (matplotlib pictures); for calibration and measurement: `pinhole` (projection,
triangulation), `body` (BODY_25 / COCO-17 keypoints, the paper's body lengths), `measurement_error`
(Monte Carlo error of body lengths), `scenes` (board poses in the common view), `render` (ray
traced camera images through the mirror)."""
