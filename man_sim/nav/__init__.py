"""Navigation: strapdown INS (:mod:`.ins`), vehicle dynamic model (:mod:`.vdm`), the generic
UKF pieces (:mod:`.ukf`), the thesis' MAN UKF (:mod:`.man`) and the 15-state GPS/INS EKF
(:mod:`.gpsins`). Nothing here imports JSBSim or :mod:`man_sim.flight`."""

from man_sim.nav.ins import STATE_NAMES, ins_step, ins_step_batch, run_ins

__all__ = ["STATE_NAMES", "ins_step", "ins_step_batch", "run_ins"]
