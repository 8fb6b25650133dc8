"""Optics of the front/back mirror stereo adapter. Pure numpy (matplotlib for plots only);
never imports build123d or the `adapter` package. Lengths in mm (scene distances in m where
named `_m`), angles in degrees at every public function; radians only inside."""
