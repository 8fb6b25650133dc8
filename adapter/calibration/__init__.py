"""After printing: calibrate the two virtual cameras from image pairs and measure with them
(OpenCV). `boards` parses board specs and detects them, `images` loads pairs, `solve` calibrates,
`files` writes and reads the results, `keypoints` triangulates OpenPose keypoints."""
