"""Readers and analyses of mfmsph output (snapshots and logs)."""

ANALYSES = ("shear_wave", "sound_wave", "kh_jet", "square_droplet", "oscillating_droplet")
"""Scenes `python -m analysis SCENE RUN_DIR` analyses (analysis/__main__.py maps them to modules)."""
