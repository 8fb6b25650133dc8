"""Parametric generator of catadioptric stereo adapters for smartphones.

Data flows one way: YAML -> validated profile (`adapter.profile`) -> resolved design
(`adapter.design`) -> part builders -> assembly -> checks -> exports and report.
Only the CAD stages import build123d.
"""

__version__ = "0.1.0"
