"""The CommonRoad single-track (ST) vehicle model, its kinematic low-speed form, and RK4.

Equations: M. Althoff, M. Koschi, S. Manzinger, "CommonRoad: Vehicle Models"
(vehicleModels_commonRoad.pdf), single-track model with linear tyres and load transfer; input
constraints as there: the steering rate is limited to [sv_min, sv_max] and stops at the angle
limits, acceleration is limited to [-a_max, a_max] and, above v_switch, to a_max * v_switch / v
(a power limit), and stops at the speed limits.

The state is CommonRoad's, referred to the centre of gravity (CoG):
    (x, y, delta, v, psi, r, beta) = CoG position, front steering angle, CoG speed along the
    velocity direction psi + beta, yaw, yaw rate, slip angle at the CoG.

Below `kinematic_below` m/s (0.5, f1tenth_gym's value; reversing is always kinematic there too)
the tyre model's 1/v terms are singular, so, as f1tenth_gym (f1tenth_gym/envs/dynamic_models/
single_track.py), the kinematic single-track model is used *at the CoG*: slip angle
beta_hat = atan(tan(delta) lr / L), yaw rate v cos(beta_hat) tan(delta) / L. Yaw rate and slip
are then not free: their derivatives are those of the kinematic values (ours are taken of
beta_hat, f1tenth_gym mixes in the state's beta), so the ST model takes over at the switch
with consistent values. The kinematic form at the CoG moves the rear axle exactly as the
rear-axle kinematic model: it turns on radius L / tan(delta).

Tyres (`tyres`): `linear` is CommonRoad's and f1tenth_gym's: each axle's lateral force is
mu F_z C_S alpha (F_z its normal load, alpha its slip angle) however large alpha grows, so a car
can corner at any lateral acceleration the steering asks for (at 7 m/s: well beyond mu g).
`saturating` caps each axle's force at mu F_z (C_S alpha clipped to [-1, 1]: past about 12
degrees of slip for the F1TENTH car the axle slides), which bounds the lateral acceleration by
mu g as friction does; below the cap the two are the same model. Not modelled either way: the
friction circle (braking or driving force taking from the lateral capacity).

The right-hand sides and the RK4 step are compiled with numba (as f1tenth_gym compiles its
model; cached beside this file, `cache=True`) on plain floats: at 7 states numpy arrays cost more
per operation than the arithmetic, and interpreted Python made RK4 a third of the env step.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from f1exp.sim.vehicle import VehicleParams

GRAVITY = 9.81  # m/s^2, the value of CommonRoad's and f1tenth_gym's published test numbers

State = tuple[float, float, float, float, float, float, float]
TYRES = ("linear", "saturating")


class SingleTrackModel:
    """Right-hand side and RK4 step of the ST model for one set of vehicle parameters."""

    def __init__(
        self, vehicle: VehicleParams, kinematic_below: float, tyres: str = "linear"
    ) -> None:
        if kinematic_below <= 0:
            raise ValueError(f"sim.kinematic_below must be > 0 m/s, got {kinematic_below}")
        if tyres not in TYRES:
            raise ValueError(f"sim.tyres must be one of {TYRES}, got {tyres!r}")
        self.vehicle = vehicle
        self.kinematic_below = float(kinematic_below)
        self.tyres = tyres
        p = vehicle
        self._L = p.wheelbase
        self._lr_over_L = p.lr / p.wheelbase
        # Factors of the ST yaw and slip equations (CommonRoad ST, f1tenth_gym single_track.py).
        self._yaw_k = p.mu * p.m / (p.I * p.wheelbase)
        self._slip_k = p.mu / p.wheelbase
        # Everything the compiled functions read, in the order listed above them (bottom).
        self.params = tuple(
            float(v)
            for v in (
                self._L, self._lr_over_L, self._yaw_k, self._slip_k, p.lf, p.lr, p.h, p.C_Sf,
                p.C_Sr, p.s_min, p.s_max, p.sv_min, p.sv_max, p.v_min, p.v_max, p.v_switch,
                p.a_max, self.kinematic_below, tyres == "saturating",
            )
        )  # fmt: skip

    # -- input constraints -----------------------------------------------------------------
    def steer_rate_limit(self, delta: float, sv: float) -> float:
        p = self.vehicle
        if (delta <= p.s_min and sv <= 0.0) or (delta >= p.s_max and sv >= 0.0):
            return 0.0
        return min(max(sv, p.sv_min), p.sv_max)

    def accel_limit(self, v: float, a: float) -> float:
        p = self.vehicle
        if (v <= p.v_min and a <= 0.0) or (v >= p.v_max and a >= 0.0):
            return 0.0
        upper = p.a_max * p.v_switch / v if v > p.v_switch else p.a_max
        return min(max(a, -p.a_max), upper)

    # -- right-hand sides and integration (compiled functions below) ----------------------
    def kinematic(self, s: State, sv: float, a: float) -> State:
        """Kinematic single-track derivative at the CoG (constrained inputs sv, a)."""
        return _kinematic(s, sv, a, self.params)

    def dynamic(self, s: State, sv: float, a: float) -> State:
        """ST derivative with longitudinal load transfer and `tyres` (needs v > 0)."""
        return _dynamic(s, sv, a, self.params)

    def derivatives(self, s: State, sv: float, a: float) -> State:
        """Constrained right-hand side: kinematic below `kinematic_below`, ST above."""
        return _derivatives(s, sv, a, self.params)

    def rk4(self, s: State, sv: float, a: float, dt: float) -> State:
        """One classical Runge-Kutta step with the inputs held (constraints re-applied at every
        stage, as CommonRoad and f1tenth_gym); the steering angle is kept inside its limits,
        which a stage taken from inside the limits can overshoot by up to sv_max * dt."""
        return _rk4(s, sv, a, dt, self.params)

    def rk4_amplification(self, dt: float) -> float:
        """Largest RK4 amplification factor of the ST model's lateral (yaw rate, slip) modes.

        They are stiffest at the lowest speed the ST model runs at (kinematic_below, where the
        1/v terms peak); checked with no, full and full reverse acceleration (load transfer).
        Above 1, a step of dt makes the integration of decaying modes blow up."""
        p, v = self.vehicle, self.kinematic_below
        worst = 0.0
        for a in (-p.a_max, 0.0, p.a_max):
            front = p.C_Sf * (GRAVITY * p.lr - a * p.h)
            rear = p.C_Sr * (GRAVITY * p.lf + a * p.h)
            jacobian = np.array(
                [
                    [-self._yaw_k * (p.lf**2 * front + p.lr**2 * rear) / v,
                     self._yaw_k * (p.lr * rear - p.lf * front)],
                    [self._slip_k * (rear * p.lr - front * p.lf) / v**2 - 1.0,
                     -self._slip_k * (rear + front) / v],
                ]
            )  # fmt: skip
            # Decaying modes only: a growing one (oversteer under load transfer) grows anyway.
            z = np.linalg.eigvals(jacobian) * dt
            z = z[z.real < 0]
            if len(z):
                amp = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
                worst = max(worst, float(amp.max()))
        return worst

    def kinematic_slip_and_yaw_rate(self, delta: float, v: float) -> tuple[float, float]:
        """(beta, r) that the kinematic model implies for this steering angle and speed."""
        beta = math.atan(self._lr_over_L * math.tan(delta))
        return beta, v * math.cos(beta) * math.tan(delta) / self._L


# -- compiled maths --------------------------------------------------------------------------
# p = SingleTrackModel.params: (L, lr / L, yaw factor mu m / (I L), slip factor mu / L, lf, lr,
# h, C_Sf, C_Sr, s_min, s_max, sv_min, sv_max, v_min, v_max, v_switch, a_max, kinematic_below,
# saturating tyres 1.0 | linear 0.0)


@numba.njit(cache=True)
def _kinematic(s, sv, a, p):
    delta, v, psi = s[2], s[3], s[4]
    L, k = p[0], p[1]
    tan_d = math.tan(delta)
    beta = math.atan(k * tan_d)
    cos_b = math.cos(beta)
    sec2_d = 1.0 / (math.cos(delta) ** 2)
    beta_dot = k * sec2_d * sv / (1.0 + (k * tan_d) ** 2)
    # d/dt of the kinematic yaw rate v cos(beta) tan(delta) / L
    r_dot = (
        a * cos_b * tan_d - v * math.sin(beta) * tan_d * beta_dot + v * cos_b * sec2_d * sv
    ) / L
    return (
        v * math.cos(psi + beta),
        v * math.sin(psi + beta),
        sv,
        a,
        v * cos_b * tan_d / L,
        r_dot,
        beta_dot,
    )


@numba.njit(cache=True)
def _dynamic(s, sv, a, p):
    delta, v, psi, r, beta = s[2], s[3], s[4], s[5], s[6]
    yaw_k, slip_k, lf, lr, h, c_sf, c_sr = p[2], p[3], p[4], p[5], p[6], p[7], p[8]
    r_v = r / v
    # Per axle: its lateral force over mu m / L = its normal-load term (g lr - a h front,
    # g lf + a h rear: F_z times L / m) times C_S alpha, capped at 1 by saturating tyres.
    grip_f = c_sf * (delta - beta - lf * r_v)
    grip_r = c_sr * (lr * r_v - beta)
    if p[18]:
        grip_f = min(max(grip_f, -1.0), 1.0)
        grip_r = min(max(grip_r, -1.0), 1.0)
    force_f = (GRAVITY * lr - a * h) * grip_f
    force_r = (GRAVITY * lf + a * h) * grip_r
    r_dot = yaw_k * (lf * force_f - lr * force_r)
    beta_dot = (slip_k / v) * (force_f + force_r) - r
    return (v * math.cos(psi + beta), v * math.sin(psi + beta), sv, a, r, r_dot, beta_dot)


@numba.njit(cache=True)
def _derivatives(s, sv, a, p):
    """The input constraints of `steer_rate_limit` and `accel_limit`, then the model."""
    delta, v = s[2], s[3]
    s_min, s_max, sv_min, sv_max = p[9], p[10], p[11], p[12]
    v_min, v_max, v_switch, a_max = p[13], p[14], p[15], p[16]
    if (delta <= s_min and sv <= 0.0) or (delta >= s_max and sv >= 0.0):
        sv = 0.0
    elif sv < sv_min:
        sv = sv_min
    elif sv > sv_max:
        sv = sv_max
    if (v <= v_min and a <= 0.0) or (v >= v_max and a >= 0.0):
        a = 0.0
    else:
        upper = a_max * v_switch / v if v > v_switch else a_max
        a = upper if a > upper else (-a_max if a < -a_max else a)
    if v < p[17]:
        return _kinematic(s, sv, a, p)
    return _dynamic(s, sv, a, p)


@numba.njit(cache=True)
def _stage(s, k, h):
    return (s[0] + h * k[0], s[1] + h * k[1], s[2] + h * k[2], s[3] + h * k[3],
            s[4] + h * k[4], s[5] + h * k[5], s[6] + h * k[6])  # fmt: skip


@numba.njit(cache=True)
def _rk4(s, sv, a, dt, p):
    k1 = _derivatives(s, sv, a, p)
    k2 = _derivatives(_stage(s, k1, 0.5 * dt), sv, a, p)
    k3 = _derivatives(_stage(s, k2, 0.5 * dt), sv, a, p)
    k4 = _derivatives(_stage(s, k3, dt), sv, a, p)
    h6 = dt / 6.0
    delta = s[2] + h6 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
    delta = min(max(delta, p[9]), p[10])
    return (
        s[0] + h6 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]),
        s[1] + h6 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]),
        delta,
        s[3] + h6 * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3]),
        s[4] + h6 * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4]),
        s[5] + h6 * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5]),
        s[6] + h6 * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6]),
    )
