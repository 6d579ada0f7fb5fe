"""Parameters of the reduced Boeing 747-100/200 longitudinal model (paper Eqs. 1-17).

:class:`B747Params` with its defaults is the **nominal design model**: what the controllers
believe. A perturbed copy (:func:`aircraft.perturbation.perturb`, Eq. 17) is the reduced *plant*.

Units: SI, except that the polynomial coefficients of Eq. 14 take angle of attack in rad,
airspeed in m/s and surface deflections in **degrees** (per surface). Stability derivatives named
``*_per_rad`` are per radian, as published.

Calibration of ``mass_kg`` and ``k_alpha``
------------------------------------------
The paper gives neither the mass nor the elevator effectiveness factor K_alpha, yet its trim at
7000 m, 230 m/s, level flight, elevators at 0 (alpha = 0.928 deg, stabilizer = 0.733 deg) fixes
both once the other parameters are chosen. With alpha and the stabilizer held at those two
values, the three trim equations (Vdot = 0, alpha_dot = 0, qdot = 0) are solved for the three
unknowns (mass, K_alpha, thrust) instead of (alpha, stabilizer, thrust):
:func:`aircraft.trim.calibrate_mass_and_k_alpha` does this on the model itself, and
``tests/test_trim.py`` checks that it reproduces the two defaults below and that the nominal
model then trims on the paper's values. Level flight makes the Vdot equation independent of
the mass, so thrust follows from drag alone; qdot = 0 then gives K_alpha and alpha_dot = 0 gives
the mass. Result (rounded to the digits kept below):

* ``mass_kg`` = 306,100 kg (solution 306,055 kg): the lift equation, including the
  stabilizer's own lift (dCL/d(delta_s) = 0.70/rad, which the paper's Eq. 6 omits) and the
  thrust component normal to the flight path. Without the stabilizer lift the same procedure
  gives 299,900 kg. Heffley's gross weight (288,773 kg) would trim at alpha = 0.675 deg.
* ``k_alpha`` = 0.842 (solution 0.8421): with the engines 2.2 m below the CG their nose-up
  moment is part of the balance; with z_eng = 0 the same procedure gives 0.677.

The model's own trim thrust is then 43.0 kN per engine, 3.3 % above the paper's 41,631 N: the
thrust balances the drag of Eq. 9, which no parameter left free could change without moving the
calibration targets, so the difference stays and is reported.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CALIBRATION_TARGET", "B747Params"]

# The paper's trim (Section V) the two calibrated parameters are fitted to: altitude m,
# airspeed m/s, alpha deg, stabilizer deg, thrust N per engine (the last only for comparison).
CALIBRATION_TARGET: dict[str, float] = {
    "altitude_m": 7000.0,
    "airspeed_mps": 230.0,
    "alpha_deg": 0.928,
    "stabilizer_deg": 0.733,
    "thrust_n_per_engine": 41_631.0,
}


@dataclass(frozen=True, slots=True)
class B747Params:
    """Physical and aerodynamic parameters of the reduced 747 model; defaults are nominal.

    Positions along the mean aerodynamic chord are fractions of the chord measured aft from its
    leading edge; ``z_cg`` is the CG's distance below the aerodynamic reference point, as a
    fraction of the chord. Deflections are positive trailing edge down (nose-down moment).
    """

    # -- mass and geometry -------------------------------------------------------------------
    mass_kg: float = 306_100.0  # calibrated to the paper's trim alpha, see module docstring
    iyy_kgm2: float = 4.488e7  # 33.1e6 slug ft^2: Heffley et al., NASA CR-2144; Roskam
    wing_area_m2: float = 511.0  # Etkin & Reid; Nelson, App. B
    chord_m: float = 8.324  # mean aerodynamic chord: Etkin & Reid; Nelson, App. B
    x_cg: float = 0.25  # CG at 25 % MAC (paper's nominal; makes 1.45 - 1.8 x_cg = 1 in Eq. 6)
    x_aero_ref: float = 0.25  # aerodynamic moment reference of the Cm polynomials, 25 % MAC
    z_cg: float = 0.0  # CG on the reference line (paper's transfer term kept for studies)
    z_eng_m: float = 2.2  # engine thrust line below the CG: JSBSim B747 engine/CG locations
    # -- control effectiveness ---------------------------------------------------------------
    k_alpha: float = 0.842  # calibrated to the paper's trim stabilizer, see module docstring
    # -- stability derivatives (per rad; rates nondimensionalised with cbar / (2 V)) ---------
    dcl_dq_per_rad: float = 6.6  # 5.0-6.6 published (Heffley, M0.8, 20 kft; Roskam); upper
    dcm_dq_per_rad: float = -20.5  # Roskam, 747-200 at 20 kft, M0.65
    cl_alphadot_per_rad: float = 7.0  # Roskam
    cm_alphadot_per_rad: float = -4.0  # Roskam
    dcl_dstab_per_rad: float = 0.70  # Roskam, stabilizer incidence derivative C_L_ih
    dcm_dstab_per_rad: float = -2.7  # Roskam, stabilizer incidence derivative C_m_ih
    # -- propulsion and environment ----------------------------------------------------------
    thrust_inclination: float = 0.0436  # sin(2.5 deg), thrust line up from body x: Eqs. 4, 16
    n_engines: int = 4  # Boeing 747-100/200; thrust is per engine (paper's 41,631 N)
    g_mps2: float = 9.80665  # standard gravity
    dynamic_pressure_factor: float = 1.0  # 1 + Delta_qbar of Eq. 17 (1.0 = nominal)
    # -- Eq. 14 polynomial coefficients (alpha rad, V m/s, deflections deg per surface) ------
    # C_D,Mach = kappa20 a^2 + kappa10 a + kappa01 V + kappa00  (Eq. 9)
    kappa20: float = 3.27
    kappa10: float = 3.48e-2
    kappa01: float = 4.45e-5
    kappa00: float = 9.92e-3
    # dCL/d(delta_ie) = dCL/d(delta_oe) = tau02 V^2 + tau01 V + tau00, per deg  (Eq. 10)
    tau02: float = -0.72e-7
    tau01: float = 2.13e-5
    tau00: float = 1.61e-3
    # C_L0 = eta10 a + eta01 V + eta00  (Eq. 11)
    eta10: float = 5.15
    eta01: float = 1.21e-3
    eta00: float = 6.15e-3
    # C_m0 = xi20 a^2 + xi10 a + xi01 V + xi00  (Eq. 12)
    xi20: float = 2.39
    xi10: float = -1.46
    xi01: float = -3.20e-4
    xi00: float = 0.12
    # dCm/d(delta_ie) = dCm/d(delta_oe) = zeta02 V^2 + zeta01 V + zeta00, per deg  (Eq. 13)
    zeta02: float = 2.18e-7
    zeta01: float = -0.58e-4
    zeta00: float = -0.88e-2
