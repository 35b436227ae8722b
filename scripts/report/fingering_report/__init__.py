"""Report scripts of the fingering toolkit: figures and an HTML/PDF report from results.h5 files.

Only results.h5 (docs/formats.md) is read; nothing of the C++ toolkit is imported.
"""
