"""The study's ``damping`` keys turned into the physical damping of the drive train.

Every damping force of the model acts between parts of the train or through the bearings,
never on an inertial ground, so that the bearing loads balance the inertia of the whole train
(:mod:`pipeline.fem.damping`, eq. 1). From the configuration:

- bearing and coupling damping (``bearings.<name>.damping``): through the bearings, part of the
  bearing loads C_B q̇;
- mesh damping c_m = 2ζ_m √(k̄ m_eq) (``damping.mesh_ratio``, ``meshes.<name>.damping_ratio``):
  internal;
- ``damping.rayleigh_stiffness`` β: β K̄ written as β on every element group (each shaft's
  elements, each mesh, each bearing or coupling), so that its bearing share β K_B is bearing
  damping and appears in the bearing loads;
- ``damping.modal_ratio`` ζ: fitted once per torque by the basis stage as internal damping
  per element group, stiffness-proportional β_g K_g and, for the shafts, relative-mass
  α_s M̃_s (:func:`pipeline.modal.damping_fit.fit_modal_ratio`), so that the undamped modes of
  the mean system up to the band's top get added ratios close to ζ (on top of the bearing and
  mesh damping). The band's top is ``modal.max_frequency`` or, by default, 2 ×
  ``solver.harmonics`` × the highest mesh frequency of the sweep (the modes stage's default);
- ``damping.rayleigh_mass`` α: refused (α M acts on the inertial ground: a force that no
  bearing carries, so the bearing loads would not balance the inertia of the train).

The basis stage (:mod:`pipeline.stages.basis`) stores the coefficients per group and the damped
drive train itself in its file (:func:`pipeline.stages.basis.damped_drive_train`), so that
every stage and both response reductions use the same damping matrix.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp
import xarray as xr

from pipeline import registry
from pipeline.config.errors import ConfigError
from pipeline.fem import assembly
from pipeline.fem.damping import damping_groups, ground_leak, with_group_damping
from pipeline.fem.model import DriveTrain
from pipeline.modal.damping_fit import DampingFit, fit_modal_ratio

#: largest accepted ground leak of the assembled damping (relative, see ``ground_leak``)
LEAK_TOLERANCE = 1e-10


def check_damping(cfg: Mapping, case: str | None = None) -> None:
    """Refuse damping that would act on the inertial ground (``damping.rayleigh_mass`` > 0):
    α M is a force on the train that no bearing carries, so the bearing loads would not
    balance the inertia of the train (see :mod:`pipeline.study.damping`)."""
    alpha = cfg["damping"]["rayleigh_mass"]
    if alpha:
        raise ConfigError(
            "damping.rayleigh_mass", alpha,
            "mass-proportional damping alpha*M acts on the inertial ground: a force on the "
            "train that no bearing carries, so the bearing loads would not balance the inertia "
            "of the train; leave it at 0 and use damping.modal_ratio (fitted as internal "
            "damping), damping.rayleigh_stiffness, or bearing and mesh damping", case)


def physical_damping(model: DriveTrain, matrices: assembly.SystemMatrices,
                     damping: dict, band_top: float | None, case: str | None = None
                     ) -> tuple[DriveTrain, np.ndarray, np.ndarray, DampingFit | None]:
    """The drive train with ``damping.rayleigh_stiffness`` and the fitted
    ``damping.modal_ratio`` added per element group.

    Parameters
    ----------
    model, matrices : the drive train (bearing and mesh damping included) and its assembly
    damping : the case's ``damping`` section
    band_top : top of the fit's band [Hz] (:func:`pipeline.modal.eigen.band_top`); needed
        when modal_ratio > 0

    Returns
    -------
    (damped drive train, β_g [s], α_g [1/s] per group of
    :func:`pipeline.fem.damping.damping_groups`, the fit or None)
    """
    groups = damping_groups(model)
    beta = np.full(len(groups), float(damping["rayleigh_stiffness"]))
    alpha = np.zeros(len(groups))
    fit = None
    ratio = float(damping["modal_ratio"])
    if ratio > 0:
        if band_top is None:
            raise ValueError("damping.modal_ratio > 0 needs the top of the fit's band")
        try:
            fit = fit_modal_ratio(model, matrices, ratio, band_top, groups)
        except ValueError as err:
            raise ConfigError("damping.modal_ratio", ratio, str(err), case) from None
        beta = beta + fit.coefficients
        alpha = alpha + fit.mass_coefficients
    return with_group_damping(model, groups, beta, alpha), beta, alpha, fit


def check_internal(model: DriveTrain, damping_matrix) -> float:
    """Ground leak of an assembled damping matrix (``ground_leak``); RuntimeError above
    :data:`LEAK_TOLERANCE`."""
    leak = ground_leak(model, damping_matrix)
    if leak > LEAK_TOLERANCE:
        raise RuntimeError(f"the damping matrix acts on the inertial ground (relative leak "
                           f"{leak:.2e}): the bearing loads would not balance the inertia")
    return leak


def damping_variables(model: DriveTrain, beta, alpha, fit: DampingFit | None,
                      leak: float) -> tuple[dict, dict, dict]:
    """(data variables, coordinates, attributes) of the damping for the basis file."""
    groups = damping_groups(model)
    data = {
        "damping_group_kind": ("damping_group", [g.kind for g in groups],
                               registry.attrs("damping_group_kind")),
        "damping_stiffness_coefficient": ("damping_group", np.asarray(beta, float),
                                          registry.attrs("damping_stiffness_coefficient")),
        "damping_mass_coefficient": ("damping_group", np.asarray(alpha, float),
                                     registry.attrs("damping_mass_coefficient")),
    }
    coords = {"damping_group": ("damping_group", [g.name for g in groups],
                                registry.attrs("damping_group"))}
    attrs = {"damping_ground_leak": float(leak)}
    if fit is not None:
        data["damping_fit_frequency"] = ("damping_fit_mode", fit.frequencies,
                                         registry.attrs("damping_fit_frequency"))
        data["damping_fit_ratio"] = ("damping_fit_mode", fit.ratios,
                                     registry.attrs("damping_fit_ratio"))
        lo, hi, rms = fit.spread
        attrs.update(damping_fit_target=fit.target, damping_fit_band=fit.band,
                     damping_fit_spread_min=lo, damping_fit_spread_max=hi,
                     damping_fit_spread_rms=rms)
    return data, coords, attrs


def stored_matrix(model_ds: xr.Dataset, prefix: str):
    """A sparse matrix of the model file from its COO triplets ``prefix_row/col/value``."""
    n = model_ds.sizes["dof"]
    return sp.csr_matrix((model_ds[f"{prefix}_value"].values,
                          (model_ds[f"{prefix}_row"].values, model_ds[f"{prefix}_col"].values)),
                         shape=(n, n))
