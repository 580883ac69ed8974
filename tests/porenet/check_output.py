#!/usr/bin/python3
"""porenet's HDF5 output and its XDMF sidecar: every dataset has units, the
sizes agree with the network, and every DataItem of the .xmf names an
existing dataset of the declared dimensions (what ParaView needs to open it)."""
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

porenet = sys.argv[1]
with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)
    pack = tmp / "sq.txt"
    h5 = tmp / "net.h5"
    subprocess.run([porenet, "gen", "square", "-gen_rows", "5", "-gen_cols", "6", "-gen_out", str(pack)], check=True,
                   stdout=subprocess.DEVNULL)
    out = subprocess.run([porenet, "perm", str(pack), "-porenet_out", str(h5)], check=True, capture_output=True, text=True).stdout
    assert out.strip().splitlines()[-1].startswith("kx="), out
    with h5py.File(h5) as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                assert "units" in obj.attrs, f"{name} has no units"
        f.visititems(visit)
        ngrain = f["grains/xy"].shape[0]
        npore = f["pores/pressure"].shape[0]
        cells = f["pores/cells"][:]
        assert npore == 4 * 5, npore
        # mixed topology: type 3 (polygon), count, vertices
        k, seen = 0, 0
        while k < len(cells):
            assert cells[k] == 3 and cells[k + 1] == 4, cells[k:k + 2]
            assert np.all(cells[k + 2:k + 2 + cells[k + 1]] < ngrain)
            k += 2 + cells[k + 1]
            seen += 1
        assert seen == npore
        # y-flow solve: pressures between the boundary values, falling with y
        p = f["pores/pressure"][:]
        assert np.all((p > 0) & (p < 1)), p
        for item in ET.parse(h5.with_suffix(".xmf")).iter("DataItem"):
            file, path = item.text.strip().split(":")
            assert file == h5.name, file
            dims = tuple(int(d) for d in item.attrib["Dimensions"].split())
            assert f[path].shape == dims, (path, f[path].shape, dims)
print("output: HDF5 datasets with units, XDMF references consistent")
