# Shared defaults of the phone library. Every phone profile in phones/ starts with
#   extends: base/common.yaml
# and overrides what differs. This file is not a phone (it has no phone: or cameras:), so it
# never validates on its own; `python -m adapter phones` lists only phones/*.yaml and skips it.
#
# Only values that are the same for every phone AND have no schema default live here. Fits,
# fasteners, slider and printer already have documented defaults in the schema
# (`python -m adapter schema` shows each with its reason): they are not repeated here.

design:
  mirror:
    # One mirror stock for the whole library, so one purchase fits every adapter.
    # First-surface glass reflects at its front face: no ghost image, and the reflecting plane
    # is the face the pocket seats against (shared optics notes, point 7).
    kind: first_surface
    # 2 mm first-surface glass is the common cut stock size (and what the Mi A2 profile used).
    thickness_mm: 2.0
    # side_mm, angle_deg and distance_mm are chosen per phone (its bump height and FOV differ),
    # so they are not shared.

targets:
  # The paper's use case: a standing adult (its "average person" of 1.8 m).
  subject_height_m: 1.8
  # The subject must fit in both views from 4 m on: the depth of an ordinary room, and just
  # above the paper's own d_min (3.69 m by its equations), so the paper's design passes.
  max_d_min_m: 4.0
  # At least a quarter of the camera's view shared by both virtual cameras at d_min; the
  # paper's design gives about 29 %, so 25 % accepts it with a small margin.
  min_common_fov_pct: 25
  # 30 mm: at 30 mm one pixel of disparity is already 9-16 cm of depth at 3-4 m
  # (dZ = Z^2 d_px / (f_px b), Mi A2 rear camera f ~3256 px); a shorter baseline is too
  # coarse for body measurements. The paper's rig gives about 40-45 mm.
  min_baseline_mm: 30
