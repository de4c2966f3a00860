"""Readers and analyses of mfmsph output (snapshots and logs).

The scenes are those of the one registry, ics.SCENES; `python -m analysis SCENE RUN_DIR` maps each
to its analysis module (analysis/__main__.py).
"""
