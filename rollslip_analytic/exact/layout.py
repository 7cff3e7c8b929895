"""The plain-array layout of the compiled kernel: regime constants and segment coefficients.

The kernel works on float64 arrays only.  Two records are laid out here, by
named column indices (the one place they are defined):

* the **regime table** ``RC``, shape ``(3, N_RC)``: one row per regime code
  (:mod:`rollslip_analytic.model.packed`), holding what
  :class:`~rollslip_analytic.exact.constants.RegimeConstants` computes (built
  once per parameter set by :func:`regime_table`); with shear harmonics or a varying
  normal load each row carries one more block of ``HB_N`` columns per harmonic
  (:mod:`.harm_constants`), ``RC[r, RC_NH]`` says how many (0 by default), and ends
  in the rolling friction limit's bin table (:data:`N_LBIN` columns);
* the **segment record** ``CF``, length ``N_CF``: a segment's start, its
  closed-form coefficients (columns up to ``N_COEF_END``) and the per-segment
  constants of the bounds and of the rolling envelope, filled lazily by the scan;
  from ``CF_HARM``, one block of ``CB_N`` columns per extra harmonic (unused by the
  single-harmonic model).

A stored segment keeps its start state and the columns :data:`COEF_COLUMNS`;
everything else is recomputed from them, bit for bit.
"""

from __future__ import annotations

import numpy as np

from ..model.params import DiskParams
from ..model.regimes import Regime
from .constants import CRITICAL, OVER, UNDER, regime_constants

__all__ = ["N_RC", "N_CF", "COEF_COLUMNS", "COEF_NAMES", "regime_table"]

# ---------------------------------------------------------------- regime table columns
(RC_S, RC_P, RC_Q, RC_A, RC_C, RC_W, RC_TACC, RC_R, RC_TAR, RC_KEXIT, RC_HP, RC_KIND, RC_OM,
 RC_KAPPA, RC_LSLOW, RC_LFAST, RC_YC, RC_DD, RC_A1R, RC_A1I, RC_A2R, RC_A2I, RC_INVDR,
 RC_INVDI, RC_OMM, RC_OMP, RC_IZR, RC_IZI, RC_BEAT, RC_WH, RC_WL, RC_OMH, RC_OML, RC_CAP,
 RC_FTERMS, RC_SFACT, RC_IR2, RC_INVR, RC_PW0R, RC_PW0I, RC_PW1R, RC_PW1I, RC_PR0R, RC_PR0I,
 RC_PR1R, RC_PR1I, RC_LIP0, RC_LIP1, RC_FMAG0, RC_FMAG1, RC_RMAG0, RC_RMAG1, RC_L,
 RC_NH, RC_HDD, RC_XM2, RC_XM3, RC_THRMIN, RC_XNOISE, RC_HFA, RC_HFB, RC_ENVX, RC_NUMAX,
 RC_XLIP, N_RC) = range(65)

#: Damping-case codes in ``RC[:, RC_KIND]``.
KIND_UNDER, KIND_CRITICAL, KIND_OVER = 0, 1, 2

# ---------------------------------------------------------------- segment record columns
(CF_T0, CF_X0, CF_V0, CF_TH0, CF_THD0, CF_VC0, CF_SPHI, CF_CPHI, CF_Y0, CF_U0, CF_U1, CF_AL0,
 CF_AL1, CF_WR, CF_WI, CF_REG,
 CF_BKIND, CF_SBEAT, CF_FAR, CF_FAI, CF_BAR, CF_BAI, CF_LA, CF_FBR, CF_FBI, CF_BBR, CF_BBI,
 CF_LB, CF_RA, CF_RB,
 CF_LIMINF, CF_M0CAP, CF_HA0, CF_HA1, CF_FA, CF_HB0, CF_HB1, CF_FB, CF_CAP0, CF_DDA0, CF_DDA1,
 CF_DDB0, CF_DDB1,
 CF_ENV, CF_EAR, CF_EAI, CF_EBR, CF_EBI, CF_EA1R, CF_EA1I,
 CF_HH0, CF_HH1, CF_PHI,
 CF_HARM) = range(54)

#: Columns of one extra harmonic's block in a regime-table row (the blocks follow
#: column ``N_RC``, ``RC[r, RC_NH]`` of them, stride ``HB_N``; see :mod:`.harm_constants`).
(HB_J, HB_NU, HB_KR, HB_KI, HB_XR, HB_XI, HB_DD, HB_IZR, HB_IZI, HB_A1R, HB_A1I, HB_A2R,
 HB_A2I, HB_INVDR, HB_INVDI, HB_OMM, HB_KMAG, HB_DA0, HB_DA1, HB_DB0, HB_DB1, HB_CAP0,
 HB_INU, HB_N) = range(24)
#: Columns of one extra harmonic's block in the segment record (from ``CF_HARM``, stride
#: ``CB_N``): its forcing ``K`` and auxiliary ``X`` amplitudes at the segment start and
#: its particular coefficient ``W = K / Z``.
CB_KR, CB_KI, CB_WR, CB_WI, CB_XR, CB_XI, CB_N = range(7)
#: The largest number of distinct extra harmonics (shear and normal-load ones together).
MAX_BLOCKS = 32
#: With extra harmonics every regime-table row ends, after its harmonic blocks, in a
#: table of ``N_LBIN`` columns: rolling, a rigorous lower bound of the friction limit's
#: harmonic part ``mu_s N(t) - mu_s N_mean`` on each of ``N_LBIN`` equal bins of the
#: forcing phase ``omega t`` modulo ``2 pi`` (each bin widened by ``LBIN_WIDEN`` of its
#: width on both sides, for the rounding of the phase); zeros in slip.  The envelope
#: skip walks it (:func:`._harm.limit_skip`).
N_LBIN = 64
LBIN_WIDEN = 1e-6
#: Length of the segment record.
N_CF = CF_HARM + CB_N * MAX_BLOCKS

#: ``CF[CF_BKIND]``: bound constants not computed yet, analytic-signal form, generic form.
BOUND_NONE, BOUND_SIGNAL, BOUND_GENERIC = 0, 1, 2

#: The closed-form coefficients a stored segment keeps (with its start time and
#: state), as columns of the segment record, and their names.
COEF_COLUMNS = (CF_VC0, CF_SPHI, CF_CPHI, CF_AL0, CF_AL1, CF_WR, CF_WI)
COEF_NAMES = ("vc_start", "sphi", "cphi", "al0", "al1", "Wr", "Wi")

_KIND = {UNDER: KIND_UNDER, CRITICAL: KIND_CRITICAL, OVER: KIND_OVER}
_ORDER = (Regime.ROLL, Regime.SLIP_POS, Regime.SLIP_NEG)


def regime_table(params: DiskParams) -> np.ndarray:
    """The regime table of ``params`` (cached on the object).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    numpy.ndarray
        Shape ``(3, N_RC + HB_N n + N_LBIN)``, one row per regime code, with one block
        of ``HB_N`` columns per distinct extra harmonic (``n = RC[r, RC_NH]``) and the
        friction limit's bin table (:data:`N_LBIN`; :mod:`.harm_constants`); ``(3,
        N_RC)`` for the single-harmonic model; shared, not to be modified.
    """
    tab = params._derived.get("_regime_table")
    if tab is not None:
        return tab
    extra = params.harmonics or params.normal_harmonics
    if extra:
        from .harm_constants import harmonic_columns, harmonic_numbers
        tab = np.zeros((3, N_RC + HB_N * len(harmonic_numbers(params)) + N_LBIN))
    else:
        tab = np.zeros((3, N_RC))
    for row, regime in zip(tab, _ORDER):
        rc = regime_constants(params, regime)
        ka = 4 if rc.s == 0 else 3
        pw, pr, lip, fmag, rmag = rc.sig_powers(ka, ka + 1)
        vals = {
            RC_S: rc.s, RC_P: rc.p, RC_Q: rc.q, RC_A: rc.A, RC_C: rc.C, RC_W: rc.omega,
            RC_TACC: rc.theta_acc, RC_R: rc.R, RC_TAR: rc.taR, RC_KEXIT: rc.k_exit,
            RC_HP: rc.hp, RC_KIND: _KIND[rc.kind], RC_OM: rc.Om, RC_KAPPA: rc.kappa,
            RC_LSLOW: rc.lam_slow, RC_LFAST: rc.lam_fast, RC_YC: rc.yc, RC_DD: float(rc.dd),
            RC_A1R: rc.a1.real, RC_A1I: rc.a1.imag, RC_A2R: rc.a2.real, RC_A2I: rc.a2.imag,
            RC_INVDR: rc.invd.real, RC_INVDI: rc.invd.imag, RC_OMM: rc.om_minus,
            RC_OMP: rc.om_plus, RC_IZR: rc.invZr, RC_IZI: rc.invZi, RC_BEAT: rc.beat,
            RC_WH: rc.w_split[0], RC_WL: rc.w_split[1], RC_OMH: rc.Om_split[0],
            RC_OML: rc.Om_split[1], RC_CAP: rc.step_cap, RC_FTERMS: rc.force_terms,
            RC_SFACT: rc.scan_factor, RC_IR2: rc.I_R2, RC_INVR: rc.inv_R,
            RC_PW0R: pw[0].real, RC_PW0I: pw[0].imag, RC_PW1R: pw[1].real,
            RC_PW1I: pw[1].imag, RC_PR0R: pr[0].real, RC_PR0I: pr[0].imag,
            RC_PR1R: pr[1].real, RC_PR1I: pr[1].imag, RC_LIP0: lip[0], RC_LIP1: lip[1],
            RC_FMAG0: fmag[0], RC_FMAG1: fmag[1], RC_RMAG0: rmag[0], RC_RMAG1: rmag[1],
            RC_L: params.L,
        }
        for col, v in vals.items():
            row[col] = v
        if extra:
            harmonic_columns(params, rc, row)
    params._derived["_regime_table"] = tab
    return tab
