"""VTU output of a sheet's reference mesh with its nodal fields (for ParaView and the renders)."""

from __future__ import annotations

import meshio
import numpy as np

from kirigami.files import atomic_path


def write_sheet_vtu(mesh, vertex_fields: dict[str, np.ndarray], path) -> None:
    """A sheet's reference mesh as VTU, atomically: vertex fields (2-vectors padded to 3, or scalars)
    and the cell field ``plastic`` (1 on the plastic, 0 on slits and removed regions)."""
    region = np.zeros(mesh.t.shape[1], dtype=np.int32)
    region[np.asarray(mesh.subdomains["plastic"])] = 1
    pts = np.c_[mesh.p.T, np.zeros(mesh.p.shape[1])]
    point_data = {k: (np.c_[v, np.zeros(len(v))] if v.ndim == 2 else v) for k, v in vertex_fields.items()}
    with atomic_path(path) as tmp:
        meshio.write(str(tmp), meshio.Mesh(pts, [("triangle", mesh.t.T)], point_data=point_data,
                                           cell_data={"plastic": [region]}), file_format="vtu")
