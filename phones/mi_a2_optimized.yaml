# Xiaomi Mi A2 with the optimizer's design. phones/mi_a2.yaml stays on the paper's design
# (beta 55 deg, b_m 25 mm, 30 mm mirrors): it is the reference reproduction.
# Chosen by optimize (2026-12-13):
#   python -m adapter optimize phones/mi_a2.yaml --out /tmp/opt --min-gap-mm 12
# its #1: d_min 1.931 m (real FOV), baseline 67.0 mm, common FOV 69.4 % (the paper's design:
# 3.69 m). --min-gap-mm 12 is the smallest near-edge gap (of 0-8, 10, 11, 12 mm) whose #1
# builds: at smaller gaps the front arm reaches into the cradle at -5 mm slider travel, the back
# window reaches the cradle's wall (10 mm) or the back mirror's view grazes the front arm (11 mm).
# (Without the gap the optimizer's best, 1.677 m, does not build.)
extends: mi_a2.yaml

design:
  mirror:
    side_mm: 50
    angle_deg: 47.9
    distance_mm: 31.4
