"""A sheet's triangle mesh extruded through the thickness into a layered tetrahedral mesh.

The upper half of the coated sheet (mid-plane symmetry, ``X3 = 0`` the mid-plane):
plastic ``0 <= X3 <= t_p / 2`` where the 2D mesh is plastic, elastomer above it up to
``t_e / 2`` (the film ``(t_e - t_p) / 2``) and through the whole half thickness where the
2D mesh is void (the slits).  Each triangle ``(a, b, c)`` of every layer is a prism,
split into three tetrahedra with the diagonal of each side face running from the bottom
of its higher-ranked vertex to the top of its lower-ranked one, a rule of the two vertices
alone, so neighbouring prisms share their face diagonals and the mesh is conforming.  The
rank is the vertex's periodic master number, the same for a node and its periodic image, so
the faces on ``X1 = 0`` and ``X1 = L`` (and ``X2 = 0``, ``H``) are split alike and the
periodic traces match: with a rank by node number they need not, and tying the nodes of
two differently split faces leaves a non-conforming (soft) periodic seam.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import skfem

from kirigami.geometry.mesh import SheetMesh


@dataclass(frozen=True)
class LayerSpec:
    """Half thicknesses (mm) and layers of the upper half: plastic ``t_p/2`` in ``n_plastic``, film in ``n_film``."""

    half_plastic: float
    film: float
    n_plastic: int
    n_film: int

    def __post_init__(self) -> None:
        if not (self.half_plastic > 0 and self.film > 0):
            raise ValueError(f"layers: plastic half thickness {self.half_plastic} and film {self.film} mm "
                             "must be positive (elastomer.thickness_mm > plastic.thickness_mm)")
        if self.n_plastic < 1 or self.n_film < 1:
            raise ValueError(f"cell_3d.layers: {self.n_plastic} plastic and {self.n_film} film layers; "
                             "at least 1 of each is allowed")

    @property
    def levels(self) -> np.ndarray:
        """``X3`` of the layer interfaces, 0 to ``t_p/2 + t_f``."""
        lower = np.linspace(0.0, self.half_plastic, self.n_plastic + 1)
        upper = np.linspace(self.half_plastic, self.half_plastic + self.film, self.n_film + 1)
        return np.r_[lower, upper[1:]]


@dataclass
class SolidMesh:
    """A layered tet mesh of a periodic cell; ``mesh.subdomains`` holds ``"plastic"`` and ``"elastomer"``."""

    mesh: skfem.MeshTet1
    width: float
    height: float
    thickness: float
    periodic_y: bool


def prism_tets(tri: np.ndarray, n_nodes: int, n_layers: int, rank: np.ndarray) -> np.ndarray:
    """Tetrahedra (4, 3 n_tri n_layers) of the prisms over ``tri`` (3, n_tri), layer by layer.

    Node ``v`` of level ``l`` is ``l n_nodes + v``.  With ``rank[a] < rank[b] < rank[c]``
    (sorted per triangle), the prism ``abc-a'b'c'`` is ``(a, b, c, a')``, ``(b, c, a', b')``,
    ``(c, a', b', c')``: its side diagonals are ``b-a'``, ``c-a'`` and ``c-b'``.
    """
    if np.any(np.diff(np.sort(rank[tri], axis=0), axis=0) == 0):
        raise ValueError("prism_tets: two vertices of a triangle share a rank")
    a, b, c = np.take_along_axis(tri, np.argsort(rank[tri], axis=0), axis=0)
    out = []
    for layer in range(n_layers):
        lo, hi = layer * n_nodes, (layer + 1) * n_nodes
        out += [np.stack([a + lo, b + lo, c + lo, a + hi]), np.stack([b + lo, c + lo, a + hi, b + hi]),
                np.stack([c + lo, a + hi, b + hi, c + hi])]
    # element e of layer l, split k: columns ordered (layer, split, triangle)
    return np.concatenate(out, axis=1)


def extrude_sheet(sm: SheetMesh, layers: LayerSpec, rank: np.ndarray) -> SolidMesh:
    """The layered tet mesh of the upper half of the coated sheet ``sm`` (see the module docstring).

    ``rank`` (n_nodes,): the vertices' periodic master numbers
    (:func:`kirigami.fem.assembly.periodic_masters` of ``sm.mesh.p``).
    """
    p2, t2 = sm.mesh.p, sm.mesh.t
    z = layers.levels
    n_nodes, n_tri, n_layers = p2.shape[1], t2.shape[1], z.size - 1
    p = np.vstack([np.tile(p2, (1, z.size)), np.repeat(z, n_nodes)[None, :]])
    t = prism_tets(t2, n_nodes, n_layers, np.asarray(rank))
    layer = np.repeat(np.arange(n_layers), 3 * n_tri)
    tri = np.tile(np.arange(n_tri), 3 * n_layers)
    plastic = sm.plastic[tri] & (layer < layers.n_plastic)
    mesh = skfem.MeshTet1(p, t).with_subdomains({"plastic": np.flatnonzero(plastic),
                                                  "elastomer": np.flatnonzero(~plastic)})
    return SolidMesh(mesh=mesh, width=sm.width, height=sm.height, thickness=float(z[-1]), periodic_y=sm.periodic_y)
