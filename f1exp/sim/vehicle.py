"""Vehicle parameters of the F1TENTH car (values in conf/vehicle/f1tenth.yaml)."""

from __future__ import annotations

from dataclasses import dataclass

from f1exp.sim.scene import Footprint


@dataclass(frozen=True)
class VehicleParams:
    """CommonRoad single-track parameters as used by f1tenth_gym (see shared REFERENCE.md)."""

    mu: float  # tyre-road friction
    C_Sf: float  # front cornering stiffness, 1/rad
    C_Sr: float  # rear cornering stiffness, 1/rad
    lf: float  # centre of gravity to front axle, m
    lr: float  # centre of gravity to rear axle, m
    h: float  # height of the centre of gravity, m
    m: float  # mass, kg
    I: float  # yaw inertia, kg m^2
    s_min: float  # steering angle limits, rad
    s_max: float
    sv_min: float  # steering rate limits, rad/s
    sv_max: float
    v_switch: float  # speed above which acceleration is power-limited, m/s
    a_max: float  # max longitudinal acceleration, m/s^2
    v_min: float  # speed limits, m/s
    v_max: float
    width: float  # body footprint, m
    length: float
    body_offset: float  # m from base_link (rear axle) forward to the body footprint's centre

    @property
    def footprint(self) -> Footprint:
        """The body's rectangle, for contacts and pictures."""
        return Footprint(self.length, self.width, self.body_offset)

    @property
    def wheelbase(self) -> float:
        return self.lf + self.lr

    def __post_init__(self) -> None:
        for name in ("m", "I", "lf", "lr", "width", "length", "a_max", "sv_max"):
            if getattr(self, name) <= 0:
                raise ValueError(f"vehicle.{name} must be > 0, got {getattr(self, name)}")
        if not self.s_min < 0 < self.s_max:
            raise ValueError(f"need vehicle.s_min < 0 < s_max, got {self.s_min}, {self.s_max}")
        if not self.v_min < self.v_max:
            raise ValueError(f"need vehicle.v_min < v_max, got {self.v_min}, {self.v_max}")
