"""Readers and analyses of mfmsph output (snapshots and logs)."""

ANALYSES = ("shear_wave", "sound_wave", "kh_jet")
"""Analysis modules with a main(argv) command line."""
