"""Rules of the elastomer-strip stage (Eqs. 7-8): the calibration of the Gent ``Jm`` from the paper's worked
example (its figure, ``strip_gent``, is in :mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

from kirigami.files import log, write_json
from kirigami.models.strip_calibration import calibration_summary


def strip_calibration(smk) -> None:
    s = calibration_summary(smk.params.cfg)
    log.info("strip: Jm = %.6g (config %.6g), eps_phi_e = %.6g (at config Jm %.6g), branch %s, %d limit point(s)",
             s["Jm"], s["Jm_config"], s["eps_phi_e"], s["eps_phi_e_config_Jm"], s["branch"], s["n_limit_points"])
    log.info("strip: w_e = %.4f mm, w_e7 = %.4f mm, lock fraction (I1-3)/Jm = %.4f, d eps_phi_e/d Jm = %.4g",
             s["w_e_mm"], s["w_e7_mm"], s["lock_fraction"], s["deps_phi_e_dJm"])
    write_json(smk.output.json, s)
