"""Self-constructing fuzzy neural network (paper Section III) estimating one nonnegative bound.

Rule ``l`` has a Gaussian fuzzy basis function (FBF, Eq. 24) over the ``m`` inputs ``z``::

    D_l   = sum_i (z_i - c_li)^2 / sigma_li^2      (>= 0)
    phi_l = exp(-D_l)
    rho   = W^T phi                                  (Eq. 27)

**Self-construction** (Eqs. 31-37, corrected). The network starts with no rule. Before each
estimate the input is compared with the existing rules. The paper's generation test
``d_min > ln(1/eps1)`` uses ``d_l = -D_l <= 0`` and so can never fire; the reading used here is
that a rule is created at ``c = z``, ``sigma = sigma_ini``, ``W = 0`` when no rule fires above
``eps1``, i.e. ``min_l D_l > ln(1/eps1)`` (always, when ``N = 0``). A rule whose firing stays
below ``eps0`` for ``removal_window_steps`` consecutive samples is removed. ``N`` never exceeds
``max_rules``: at the cap a novel input creates nothing.

**Adaptation** (Eqs. 53-58, with the safeguards the paper omits). With a nonnegative ``drive``
``a`` (1 for the rho_1 network, ``rho1 + (1 + rho2)||F|| + eta`` for the rho_2 network, as in
Eqs. 56-58) and learning rates ``gamma``::

    W_l      += dt gamma_W     a phi_l
    c_li     += dt gamma_c     a W_l dphi_l/dc_li
    sigma_li += dt gamma_sigma a W_l dphi_l/dsigma_li

with the FBF gradients of Eqs. 41-42, ``dphi_l/dc_li = 2 phi_l (z_i - c_li) / sigma_li^2`` and
``dphi_l/dsigma_li = 2 phi_l (z_i - c_li)^2 / sigma_li^3``.

Laws 53-55 alone never stop growing (``phi >= 0``), so adaptation runs only while
the caller says the sliding variable is outside its dead zone, and after every step each weight,
centre and width is projected onto its box (Assumption 2: ``|W| <= W_bar``,
``c_lower <= c <= c_upper``, ``0 < sigma_lower <= sigma <= sigma_upper``; Figs. 7-10 plot these
bounds, exposed here as attributes). The output is clipped to ``[0, output_max]`` (for rho_2,
``output_max < 1`` keeps Assumption 1's ``rho_2 < 1``). Updates are explicit Euler steps at the
controller rate.

Switching adaptation of centres or widths off, or self-construction off with a fixed initial
rule grid, gives the paper's comparison estimators (``ftac.estimators``).
"""

from __future__ import annotations

import math

import numpy as np

from aircraft.errors import FtacError

__all__ = ["SCFNN", "fbf", "fbf_gradients", "grid_centres"]


def fbf(z: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Gaussian fuzzy basis functions (Eq. 24).

    Parameters
    ----------
    z : numpy.ndarray
        Input, shape (m,).
    centres, widths : numpy.ndarray
        Shape (N, m), indexed by rule and input.

    Returns
    -------
    numpy.ndarray
        Firing strengths ``phi``, shape (N,), in (0, 1].
    """
    u = (np.asarray(z, dtype=float) - centres) / widths
    return np.exp(-np.einsum("ij,ij->i", u, u))


def fbf_gradients(
    z: np.ndarray, centres: np.ndarray, widths: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives of each rule's FBF w.r.t. its own centres and widths (Eqs. 41-42).

    Returns
    -------
    dphi_dc, dphi_dsigma : numpy.ndarray
        Shape (N, m): ``dphi_l / dc_li`` and ``dphi_l / dsigma_li``.
    """
    d = np.asarray(z, dtype=float) - centres
    phi = fbf(z, centres, widths)[:, None]
    return 2.0 * phi * d / widths**2, 2.0 * phi * d**2 / widths**3


def grid_centres(lower: np.ndarray, upper: np.ndarray, points_per_input: int) -> np.ndarray:
    """Centres of a regular grid of rules, shape (points_per_input**m, m)."""
    axes = [np.linspace(lo, hi, points_per_input) for lo, hi in zip(lower, upper, strict=True)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in mesh], axis=1)


def _as_bounds(value: float | tuple[float, float] | np.ndarray, m: int, what: str) -> np.ndarray:
    """Per-input ``(lower, upper)`` bounds, shape (2, m), from a pair or a (2, m) array."""
    arr = np.asarray(value, dtype=float)
    if arr.shape == (2,):
        arr = np.repeat(arr[:, None], m, axis=1)
    if arr.shape != (2, m) or not np.all(np.isfinite(arr)) or np.any(arr[0] >= arr[1]):
        raise FtacError(f"scfnn: {what} must be (lower, upper) with lower < upper, got {value!r}")
    return arr


class SCFNN:
    """One SCFNN bound estimator (rules, weights, centres, widths adapt online).

    Parameters
    ----------
    n_inputs : int
        Dimension ``m`` of the input ``z``.
    width_init : float
        ``sigma_ini`` of a new rule, input units.
    generation_firing : float
        ``eps1`` in (0, 1): a rule is created when no rule fires above it.
    removal_firing : float
        ``eps0`` in (0, 1): a rule firing below it for ``removal_window_steps`` samples is removed.
    removal_window_steps : int
        Consecutive low-firing samples before removal (>= 1).
    max_rules : int
        Cap on ``N``.
    weight_rate, centre_rate, width_rate : float
        Learning rates ``gamma_W`` (output units per second per unit drive), ``gamma_c``,
        ``gamma_sigma`` (>= 0; 0 freezes that parameter).
    weight_bound : float
        ``W_bar``: every weight stays in ``[-W_bar, W_bar]``.
    centre_bounds, width_bounds : (float, float) or array of shape (2, m)
        Projection boxes of centres and widths (``width_bounds[0] > 0``).
    output_max : float
        Upper clip of the output (``inf``: none); the output is also clipped below at 0.
    self_construct : bool
        Create and remove rules (False: the rule base stays at ``initial_centres``).
    initial_centres : array of shape (N0, m), optional
        Rules present after :meth:`reset` (default none: the network starts empty).
    initial_widths : float or array of shape (N0, m), optional
        Their widths (default ``width_init``).

    Attributes
    ----------
    n_rules_ : int
        Current number of rules ``N``.
    weights_ : numpy.ndarray
        Shape (N,).
    centres_, widths_ : numpy.ndarray
        Shape (N, m), indexed by rule and input.
    phi_ : numpy.ndarray
        Firing strengths at the last input, shape (N,).
    output_ : float
        Last estimate.
    rules_created_, rules_removed_ : int
        Counts since :meth:`reset`.
    """

    def __init__(
        self,
        n_inputs: int = 2,
        *,
        width_init: float = 0.5,
        generation_firing: float = 0.25,
        removal_firing: float = 0.01,
        removal_window_steps: int = 500,
        max_rules: int = 10,
        weight_rate: float = 1.0,
        centre_rate: float = 1.0,
        width_rate: float = 1.0,
        weight_bound: float = 10.0,
        centre_bounds: float | tuple[float, float] | np.ndarray = (-5.0, 5.0),
        width_bounds: float | tuple[float, float] | np.ndarray = (0.1, 3.0),
        output_max: float = math.inf,
        self_construct: bool = True,
        initial_centres: np.ndarray | None = None,
        initial_widths: float | np.ndarray | None = None,
    ) -> None:
        self.n_inputs = int(n_inputs)
        self.width_init = float(width_init)
        self.generation_firing = float(generation_firing)
        self.removal_firing = float(removal_firing)
        self.removal_window_steps = int(removal_window_steps)
        self.max_rules = int(max_rules)
        self.weight_rate = float(weight_rate)
        self.centre_rate = float(centre_rate)
        self.width_rate = float(width_rate)
        self.weight_bound = float(weight_bound)
        self.centre_bounds = _as_bounds(centre_bounds, self.n_inputs, "centre_bounds")
        self.width_bounds = _as_bounds(width_bounds, self.n_inputs, "width_bounds")
        self.output_max = float(output_max)
        self.self_construct = bool(self_construct)
        self.initial_centres = None if initial_centres is None else np.array(initial_centres, float)
        self.initial_widths = initial_widths
        self._validate()

    def _validate(self) -> None:
        m = self.n_inputs
        if m < 1:
            raise FtacError(f"scfnn: n_inputs must be >= 1, got {m}")
        for name in ("generation_firing", "removal_firing"):
            value = getattr(self, name)
            if not 0.0 < value < 1.0:
                raise FtacError(f"scfnn: {name} must be in (0, 1), got {value!r}")
        if self.removal_window_steps < 1:
            raise FtacError("scfnn: removal_window_steps must be >= 1")
        if self.max_rules < 1:
            raise FtacError("scfnn: max_rules must be >= 1")
        for name in ("weight_rate", "centre_rate", "width_rate"):
            if not getattr(self, name) >= 0.0:
                raise FtacError(f"scfnn: {name} must be >= 0, got {getattr(self, name)!r}")
        if not self.weight_bound > 0.0:
            raise FtacError(f"scfnn: weight_bound must be > 0, got {self.weight_bound!r}")
        if not self.width_bounds[0].min() > 0.0:
            raise FtacError("scfnn: width_bounds lower limit must be > 0")
        if not self.width_bounds[0].max() <= self.width_init <= self.width_bounds[1].min():
            raise FtacError(f"scfnn: width_init {self.width_init!r} is outside width_bounds")
        if not self.output_max > 0.0:
            raise FtacError(f"scfnn: output_max must be > 0, got {self.output_max!r}")
        if self.initial_centres is not None:
            c = self.initial_centres
            if c.ndim != 2 or c.shape[1] != m or c.shape[0] > self.max_rules:
                raise FtacError(
                    f"scfnn: initial_centres must have shape (N0 <= max_rules, {m}), got {c.shape}"
                )

    # -- state ------------------------------------------------------------------------------
    def reset(self) -> None:
        """Forget everything learned: back to the initial rule base (empty by default)."""
        m = self.n_inputs
        if self.initial_centres is None:
            centres = np.zeros((0, m))
            widths = np.zeros((0, m))
        else:
            centres = np.clip(self.initial_centres, self.centre_bounds[0], self.centre_bounds[1])
            w0 = self.width_init if self.initial_widths is None else self.initial_widths
            widths = np.clip(
                np.broadcast_to(np.asarray(w0, float), centres.shape),
                self.width_bounds[0],
                self.width_bounds[1],
            )
        self.centres_ = np.array(centres, dtype=float)
        self.widths_ = np.array(widths, dtype=float)
        self.weights_ = np.zeros(len(centres))
        self.stale_steps_ = np.zeros(len(centres), dtype=np.int64)
        self.phi_ = np.zeros(len(centres))
        self.output_ = 0.0
        self.rules_created_ = 0
        self.rules_removed_ = 0
        self._z = np.zeros(m)  # last input, for the adaptation step
        self._generation_distance = math.log(1.0 / self.generation_firing)
        self._lo_c, self._hi_c = self.centre_bounds
        self._lo_s, self._hi_s = self.width_bounds

    @property
    def n_rules_(self) -> int:
        """Current number of rules."""
        return len(self.weights_)

    # -- one sample -------------------------------------------------------------------------
    def estimate(self, z: np.ndarray) -> float:
        """Self-construct on input ``z`` (shape (m,)) and return the bound estimate.

        Caches the firing strengths for the following :meth:`adapt`.
        """
        z = self._z = np.asarray(z, dtype=float)
        u = (z - self.centres_) / self.widths_
        dist = (u * u).sum(axis=1)
        if self.self_construct:
            dist = self._construct(z, dist)
        phi = self.phi_ = np.exp(-dist)
        out = float(self.weights_ @ phi)
        out = 0.0 if out < 0.0 else (self.output_max if out > self.output_max else out)
        self.output_ = out
        return out

    def _construct(self, z: np.ndarray, dist: np.ndarray) -> np.ndarray:
        """Rule removal then generation; returns ``D_l`` for the rules that remain."""
        n = len(dist)
        if n:
            low = dist > -math.log(self.removal_firing)  # firing below eps0
            stale = self.stale_steps_
            stale += 1
            stale[~low] = 0
            drop = stale >= self.removal_window_steps
            if drop.any():
                keep = ~drop
                self.centres_ = self.centres_[keep]
                self.widths_ = self.widths_[keep]
                self.weights_ = self.weights_[keep]
                self.stale_steps_ = stale[keep]
                dist = dist[keep]
                self.rules_removed_ += int(drop.sum())
                n = len(dist)
        if (n == 0 or dist.min() > self._generation_distance) and n < self.max_rules:
            c_new = np.clip(z, self._lo_c, self._hi_c)
            w_new = np.full(self.n_inputs, self.width_init)
            self.centres_ = np.vstack([self.centres_, c_new])
            self.widths_ = np.vstack([self.widths_, w_new])
            self.weights_ = np.append(self.weights_, 0.0)
            self.stale_steps_ = np.append(self.stale_steps_, 0)
            u = (z - c_new) / w_new
            dist = np.append(dist, float(u @ u))
            self.rules_created_ += 1
        return dist

    def adapt(self, drive: float, dt_s: float) -> None:
        """One Euler step of the adaptive laws at the last input, then projection.

        Parameters
        ----------
        drive : float
            Nonnegative factor ``a`` of the laws (see module docstring).
        dt_s : float
            Step, s.
        """
        if not len(self.weights_):
            return
        phi = self.phi_
        w = self.weights_
        k = dt_s * drive
        if self.centre_rate > 0.0 or self.width_rate > 0.0:
            d = self._z - self.centres_
            s = self.widths_
            g = (2.0 * k) * (phi * w)[:, None] * d / (s * s)  # dphi/dc * W * k
            if self.centre_rate > 0.0:
                c = self.centres_ + self.centre_rate * g
                np.clip(c, self._lo_c, self._hi_c, out=c)
                self.centres_ = c
            if self.width_rate > 0.0:
                s = s + self.width_rate * g * d / s  # dphi/dsigma = dphi/dc * d / sigma
                np.clip(s, self._lo_s, self._hi_s, out=s)
                self.widths_ = s
        w = w + (k * self.weight_rate) * phi
        np.clip(w, -self.weight_bound, self.weight_bound, out=w)
        self.weights_ = w

    # -- for plots --------------------------------------------------------------------------
    def projection_bounds(self) -> dict[str, np.ndarray | float]:
        """The boxes of Assumption 2 that parameters are projected onto (Figs. 7-10).

        Returns
        -------
        dict
            ``weight_bound`` (float), ``centre_lower``, ``centre_upper``, ``width_lower``,
            ``width_upper`` (arrays of shape (m,)), ``output_max`` (float).
        """
        return {
            "weight_bound": self.weight_bound,
            "centre_lower": self.centre_bounds[0].copy(),
            "centre_upper": self.centre_bounds[1].copy(),
            "width_lower": self.width_bounds[0].copy(),
            "width_upper": self.width_bounds[1].copy(),
            "output_max": self.output_max,
        }

    def parameter_extremes(self) -> dict[str, np.ndarray]:
        """Per-input max and min over the rules of centres and widths now, shape (m,) each
        (NaN without rules): the traces of Figs. 7-10."""
        if not len(self.weights_):
            nan = np.full(self.n_inputs, np.nan)
            return {"centre_max": nan, "centre_min": nan, "width_max": nan, "width_min": nan}
        return {
            "centre_max": self.centres_.max(axis=0),
            "centre_min": self.centres_.min(axis=0),
            "width_max": self.widths_.max(axis=0),
            "width_min": self.widths_.min(axis=0),
        }
