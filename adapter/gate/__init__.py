"""The design gate: checks of the geometry that will be printed, before anything is exported."""
