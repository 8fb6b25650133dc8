base: &b {angle_deg: 50}
design:
  mirror:
    <<: *b
