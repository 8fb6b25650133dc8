# Xiaomi Mi A2 (2018), the phone of the paper "Catadioptric stereo on a smartphone".
# Numbers from spec sheets, teardowns and photos; every number says where it came from.
# Lengths in mm, angles in degrees. Camera positions: phone upright, seen from that camera's face.
# Shared targets and the mirror stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Xiaomi Mi A2
  body:
    height_mm: 158.7
    width_mm: 75.4
    thickness_mm: 7.3
    corner_radius_mm: 8.5
    provenance:
      default: {status: sourced, note: "LineageOS device tree README, github.com/xiaomi-sdm660/android_device_xiaomi_jasmine_sprout"}
      corner_radius_mm: {status: estimated, note: "about 8-9 mm from photos; unverified"}
  # Estimated: a 5.99" 18:9 screen is about 136 mm tall in a 158.7 mm body; the front camera
  # (8 mm from the top) sits in the top bezel, about 11 mm deep (judged from photos).
  screen_top_bezel_mm: 11
  clamp_end: top
  keep_out:
    # Seen from the screen: power button and volume rocker on the right edge.
    - {name: volume rocker and power button, side: right, start_mm: 28, length_mm: 62, provenance: {status: estimated, note: "guessed from product photos"}}
    # Top edge: IR blaster and noise-cancelling microphone near the middle.
    - {name: IR blaster and microphone, side: top, start_mm: 22, length_mm: 32, provenance: {status: estimated, note: "guessed from product photos"}}

cameras:
  back:
    # The 12 MP Sony IMX486 main camera; vertical dual camera in the top-left corner seen from the back.
    optical_centre: {from_top_mm: 10, from_left_mm: 10}
    bump: {centre_from_top_mm: 17, centre_from_left_mm: 10, width_mm: 10, length_mm: 24, height_mm: 0.8, corner_radius_mm: 4}
    fov: {focal_length_mm: 4.07, sensor_width_mm: 5.0, sensor_height_mm: 3.75}
    image: {width_px: 4000, height_px: 3000}
    sensor_long_side_along: phone_length
    provenance:
      optical_centre: {status: estimated, note: "top-left corner per ibtimes.co.in; offsets guessed; which lens is the main one is not sourced"}
      bump: {status: estimated, note: "dual-camera island size and height guessed from photos"}
      fov.focal_length_mm: {status: sourced, note: "vendor camera_config.xml (Mi 6X = Mi A2 hardware), github TingyiChen/vendor_xiaomi_wayne"}
      fov: {status: estimated, note: "5.00 x 3.75 mm from 4000 x 3000 px at 1.25 um (commonly quoted, unsourced); camera_config.xml LensInfo says 76.9 x 57.6 deg, which does not match f = 4.07 mm"}
      image: {status: estimated, note: "12 MP 4:3; not verified"}
  front:
    # The 20 MP Sony IMX376 in the top bezel; flush lens.
    optical_centre: {from_top_mm: 8, from_left_mm: 47.7}
    bump: null
    fov: {focal_length_mm: 3.86, sensor_width_mm: 5.184, sensor_height_mm: 3.88}
    image: {width_px: 5184, height_px: 3880}
    sensor_long_side_along: phone_length
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "in the top bezel (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "side of the earpiece not found; guessed 10 mm right of centre"}
      fov.focal_length_mm: {status: sourced, note: "camera_config.xml (module sunny: 3.86, ofilm: 3.82)"}
      fov: {status: estimated, note: "5184 x 3880 px at 1.0 um (commonly quoted); gives the paper's 80 deg diagonal"}
      image: {status: estimated, note: "20 MP 4:3; not verified"}

design:
  # The paper's design, kept as the reference reproduction: beta 55 deg, b_m 25 mm, 30 mm
  # square mirrors (kind and thickness from the base). `python -m adapter optimize` finds a far
  # better one (about 1.7 m); mi_a2_optimized.yaml is that design.
  mirror:
    side_mm: 30
    angle_deg: 55
    distance_mm: 25

targets:
  # A user of the paper's rig: its design needs the subject 4.5 m away by the 3D model (the
  # paper's closed form says 3.69 m, but the cameras' own FOV clips the inner rays and the
  # baseline is 45 mm, not 50), so a room about 5 m deep. The base's 4 m would fail it.
  max_d_min_m: 5.0
