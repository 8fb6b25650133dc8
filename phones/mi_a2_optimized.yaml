# Written by `python -m adapter optimize ...` (python -m adapter optimize phones/mi_a2.yaml --write-overlay phones/mi_a2_optimized.yaml).
# d_min 1.850 m (outer rays), 1.914 m at the worse end of the +/-2 mm slider travel; baseline 59.6 mm; 129 mm of depth per pixel of disparity at the working distance.
extends: mi_a2.yaml
design:
  mirror:
    angle_deg: 47.4
    distance_mm: 26.6
    side_mm: 50
  slider:
    travel_mm: 2
