"""Readers and analyses of mfmsph output (snapshots and logs): the generic analysis library.

Snapshots and logs (analysis/snapshot.py, analysis/params.py), conservation and blow-up checks,
wall surfaces, liquid fragments, the energy budget, the drop's exact normal modes and the other
pieces the scenes' analyses share. Each scene's own analysis lives with its scene
(benchmarks/scenes/, the one registry); `python -m analysis SCENE RUN_DIR` runs it.
"""
