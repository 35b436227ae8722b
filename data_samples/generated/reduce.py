"""Reduces a `fingering simulate` particles.h5 to this sample (README.md):
    /usr/bin/python3 reduce.py SRC.h5 DST.h5 STEP CSTEP
keeps every STEP-th snapshot; per snapshot only id, type, position, radius, mass and the gas
group; the contact rows (id_i, id_j, force, contact_point, wall_mesh_id, periodic) only in every
CSTEP-th kept snapshot; gzip level 9. What `fingering dumps` needs, nothing else: velocity,
omega, force, density and the contacts' position_i/j are left out."""
import os
import sys

import h5py

src_path, dst_path, step, cstep = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
keep = {"id", "type", "position", "radius", "mass"}
keep_contacts = {"id_i", "id_j", "force", "contact_point", "wall_mesh_id", "periodic"}
with h5py.File(src_path, "r") as src, h5py.File(dst_path, "w") as dst:
    for k, v in src.attrs.items():
        dst.attrs[k] = v
    out = dst.create_group("snapshots")
    names = sorted(src["snapshots"])[::step]
    for i, n in enumerate(names):
        s = src["snapshots"][n]
        d = out.create_group(f"{i:06d}")
        for k, v in s.attrs.items():
            d.attrs[k] = v

        def copy(group, target, wanted):
            for k, v in group.attrs.items():
                target.attrs[k] = v
            for name, obj in group.items():
                if isinstance(obj, h5py.Dataset) and (wanted is None or name in wanted):
                    ds = target.create_dataset(name, data=obj[()], compression="gzip",
                                               compression_opts=9, shuffle=True)
                    for k, v in obj.attrs.items():
                        ds.attrs[k] = v

        copy(s, d, keep)
        if "gas" in s:
            copy(s["gas"], d.create_group("gas"), None)
        if "contacts" in s and i % cstep == 0:
            copy(s["contacts"], d.create_group("contacts"), keep_contacts)
    dst.attrs["snapshot_count"] = len(names)
    dst.attrs["reduced"] = (f"data_samples/generated/reduce.py {os.path.basename(src_path)} "
                            f"STEP={step} CSTEP={cstep}")
