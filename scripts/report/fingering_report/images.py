"""Kind "images" (`fingering images`): the growth analysis (growth.py) of a camera's frames,
plus the frame folder's own rows (input, skipped frames, overhangs)."""
from . import growth
from .formatting import NA, num


def per_file_figures(r):
    """(name, heading, function) of the figures for one file, in report order."""
    return growth.figures()


def summary_rows(r):
    s = r.summary
    return growth.summary_rows(r) + [
        ("input", s.get("input") or NA),
        ("skipped frames", num(s.get("skipped_frames"))),
        ("frames with overhangs", num(s.get("frames_with_overhangs"))),
    ] + growth.note_rows(r)


def key_numbers(r):
    return growth.key_numbers(r)
