"""Coarse settings shared by the FE tests (the study's defaults are in config.yaml)."""

COARSE_MESH = {"order": 2, "size_slit_mm": 0.3, "size_panel_mm": 2.0, "size_hinge_mm": 0.3}


def coarse(cfg: dict) -> dict:
    return {**cfg, "mesh": dict(COARSE_MESH)}
