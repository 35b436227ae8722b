"""Reads the file written by h5_writer_test.cpp (write_content) with h5py, as the report scripts
do, and checks every value, shape, type and attribute. Prints 'ok' and exits 0, else raises."""
import sys

import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["format"] == "fingering-results", f.attrs["format"]
    assert isinstance(f.attrs["format"], str), "string attributes come back as str"
    assert f.attrs["format_version"] == 1 and f.attrs["format_version"].dtype == np.int64
    assert f.attrs["pi"] == 3.141592653589793
    g = f["g"]
    x = g["x_mm"]
    assert x.dtype == np.float64 and x.shape == (5,)
    assert list(x[()]) == [0.5, -1.25, 3e-300, 1e300, 0.0]
    assert x.attrs["units"] == "mm" and x.attrs["description"] == "column positions"
    m = g["m"]
    assert m.shape == (2, 3) and m[1, 0] == 4.0 and m.attrs["units"] == "1/s"
    assert "description" not in m.attrs
    a = g["a"][()]
    assert a.shape == (2, 3, 4)
    assert np.array_equal(a, (np.arange(24) - 7.5).reshape(2, 3, 4))
    assert g["empty"].shape == (0,) and g["empty"].attrs["units"] == "s"
    i = g["i"]
    assert i.dtype == np.int64 and list(i[()]) == [-9000000000, 0, 7, 9000000000]
    assert "units" not in i.attrs and i.attrs["description"] == "counts"
    u = g["u"]
    assert u.dtype == np.uint8 and u.shape == (2, 3) and u[0, 2] == 255
    im = g["images"]
    assert im.dtype == np.uint8 and im.shape == (3, 4, 5)
    assert im.compression == "gzip" and im.chunks == (1, 4, 5)
    assert np.array_equal(im[()].ravel(), (np.arange(60) * 7 % 256).astype(np.uint8))
    names = [s.decode() if isinstance(s, bytes) else s for s in g["names"][()]]
    assert names == ["grew", "", "no growth", "\u00b5m (micro, UTF-8)"], names
    assert g["sub"].attrs["note"] == "nested"
print("ok")
