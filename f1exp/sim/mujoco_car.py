"""The MJCF of an F1TENTH car: chassis on planar joints, Ackermann steering, rolling wheels.

Bodies (base_link = the chassis frame = rear-axle centre at wheel-axle height):
  chassis: slide x, slide y, slide z, hinge yaw (no roll or pitch: the car is 1/10 scale and stiff,
           and these four joints are all the single-track model has too); a box of the footprint
           is the one car geom that touches walls.
  rear wheels: hinges about the axle; front: a steering knuckle (hinge about z, a position
           actuator each) carrying a wheel hinge. Wheels are spheres on the ground with friction
           vehicle.mu: rolling is free along the wheel and resisted sideways by Coulomb friction,
           so at low speed the rear axle moves along the car's heading and the car turns about
           the point where the wheel axes meet: radius wheelbase / tan(steer) (Ackermann).
  drive: a velocity servo acting on the chassis along its heading at base_link, force =
         m * speed_gain * (v_target - v), clamped to m * a_max (a P speed controller with the
         acceleration limit; the wheels roll freely). One chassis force instead of wheel torques
         avoids needing a differential between wheels that turn at different speeds in a bend.
Masses: the chassis carries the rest of vehicle.m, its inertial frame is placed so that the whole
car's centre of mass is lr ahead of the rear axle and its yaw inertia about it is vehicle.I.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from f1exp.sim.scene import BODY_BIT, CAR_GROUP, WHEEL_BIT
from f1exp.sim.vehicle import VehicleParams

STEER_JOINTS = ("steer_left", "steer_right")
WHEEL_JOINTS = ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")


@dataclass(frozen=True)
class CarSpec:
    """Geometry and low-level control of the simulated car (conf/sim/mujoco.yaml, `car`)."""

    track_width: float  # m between the left and right wheel centres
    wheel_radius: float  # m
    wheel_mass: float  # kg each (part of vehicle.m)
    knuckle_mass: float  # kg each, the steering knuckle (part of vehicle.m)
    body_height: float  # m, height of the collision box of the footprint
    ground_clearance: float  # m under that box
    steer_kp: float  # N m / rad, steering servo stiffness
    steer_damping: float  # N m s / rad on each steering hinge
    steer_armature: float  # kg m^2 added to each steering hinge (servo and linkage inertia)
    speed_gain: float  # 1/s: commanded acceleration per m/s of speed error

    def __post_init__(self) -> None:
        for name in (
            "track_width",
            "wheel_radius",
            "wheel_mass",
            "knuckle_mass",
            "body_height",
            "steer_kp",
            "steer_armature",
            "speed_gain",
        ):
            if getattr(self, name) <= 0:
                raise ValueError(f"sim.car.{name} must be > 0, got {getattr(self, name)}")
        if self.ground_clearance < 0 or self.steer_damping < 0:
            raise ValueError("sim.car.ground_clearance and sim.car.steer_damping must be >= 0")


def ackermann(steer: float, wheelbase: float, track_width: float) -> tuple[float, float]:
    """Left and right wheel angles whose axes meet on the rear axle line at the turn centre of a
    bicycle with front angle `steer`: tan(d_side) = L tan(d) / (L -+ w/2 tan(d))."""
    t = math.tan(steer)
    half = 0.5 * track_width
    return math.atan2(wheelbase * t, wheelbase - half * t), math.atan2(
        wheelbase * t, wheelbase + half * t
    )


def bicycle_angle(left: float, right: float, wheelbase: float, track_width: float) -> float:
    """The bicycle angle of a pair of wheel angles: the inverse of `ackermann` (exact for an
    Ackermann pair, the cot-average cot d = (cot d_l + cot d_r) / 2 otherwise)."""
    tl, tr = math.tan(left), math.tan(right)
    if tl * tr <= 0.0:  # straight ahead, or wheels briefly on opposite sides: mean angle
        return 0.5 * (left + right)
    return math.atan(2.0 * tl * tr / (tl + tr))


def chassis_inertial(car: CarSpec, vehicle: VehicleParams) -> tuple[float, float, float]:
    """(mass, x of its centre of mass from base_link, yaw inertia about it) of the chassis that
    make the whole car weigh vehicle.m, with its centre of mass lr ahead of the rear axle and
    yaw inertia vehicle.I about it."""
    L, r, hw = vehicle.wheelbase, car.wheel_radius, 0.5 * car.track_width
    wheel_inertia = 0.4 * car.wheel_mass * r**2  # solid sphere
    knuckle_inertia = 0.4 * car.knuckle_mass * r**2  # taken as a sphere of the wheel's size
    m_chassis = vehicle.m - 4 * car.wheel_mass - 2 * car.knuckle_mass
    if m_chassis <= 0:
        raise ValueError("sim.car wheel and knuckle masses exceed vehicle.m")
    # Place the chassis's centre of mass so the whole car's lies lr ahead of the rear axle, then
    # give it the yaw inertia the wheels and knuckles leave of vehicle.I (parallel axis theorem).
    wheel_mass_front = 2 * (car.wheel_mass + car.knuckle_mass)
    x_chassis = (vehicle.m * vehicle.lr - wheel_mass_front * L) / m_chassis
    parts = [(car.wheel_mass + car.knuckle_mass, L - vehicle.lr), (car.wheel_mass, -vehicle.lr)]
    izz = vehicle.I - m_chassis * (x_chassis - vehicle.lr) ** 2
    izz -= sum(2 * mass * (dx**2 + hw**2) for mass, dx in parts)
    izz -= 4 * wheel_inertia + 2 * knuckle_inertia
    if izz <= 0:
        raise ValueError(
            f"sim.car masses leave no yaw inertia for the chassis (vehicle.I = {vehicle.I})"
        )
    return m_chassis, x_chassis, izz


def chassis_contact_sensor(prefix: str = "") -> str:
    """The MJCF sensor `{prefix}chassis_contacts`: how many contacts the chassis box has (only
    walls and other cars' boxes can touch it), computed with the accelerations, so after
    mj_step2 it describes the state that physics step started from."""
    return (
        f'<contact name="{prefix}chassis_contacts" geom1="{prefix}chassis" data="found" num="1"/>'
    )


def car_mjcf(
    car: CarSpec,
    vehicle: VehicleParams,
    prefix: str = "",
    body_group: int = CAR_GROUP,
    body_contype: int = BODY_BIT,
    body_conaffinity: int = 0,
) -> tuple[str, str]:
    """(body XML, actuator XML) of the car; actuators: steer_left, steer_right, drive.

    Several cars in one model (f1exp.sim.mujoco_cars) each get their own `prefix` before every
    name, their body box its own geom group (the other cars' LiDAR sees only that group) and
    contact bits that let bodies touch each other; the defaults are the one car's model."""
    n = prefix
    L, r, hw = vehicle.wheelbase, car.wheel_radius, 0.5 * car.track_width
    knuckle_inertia = 0.4 * car.knuckle_mass * r**2  # taken as a sphere of the wheel's size
    m_chassis, x_chassis, izz = chassis_inertial(car, vehicle)
    hz = 0.5 * car.body_height
    box_z = car.ground_clearance + hz - r  # box centre relative to the axle-height chassis frame
    wheel_geom = (
        f'type="sphere" size="{r:.12g}" mass="{car.wheel_mass:.12g}" group="{CAR_GROUP}" '
        f'contype="{WHEEL_BIT}" conaffinity="0" friction="{vehicle.mu:.12g} 0 0"'
    )

    def wheel(name: str, y: float) -> str:
        return (
            f'<body name="{n}{name}" pos="0 {y:.12g} 0"><joint name="{n}{name}" type="hinge" '
            f'axis="0 1 0"/><geom name="{n}{name}" {wheel_geom}/></body>'
        )

    def knuckle(side: str, y: float) -> str:
        k_i = f"{knuckle_inertia:.12g}"
        return (
            f'<body name="{n}knuckle_{side}" pos="{L:.12g} {y:.12g} 0">'
            f'<inertial pos="0 0 0" mass="{car.knuckle_mass:.12g}" '
            f'diaginertia="{k_i} {k_i} {k_i}"/>'
            f'<joint name="{n}steer_{side}" type="hinge" axis="0 0 1" '
            f'damping="{car.steer_damping:.12g}" armature="{car.steer_armature:.12g}"/>'
            f"{wheel('wheel_f' + side[0], 0.0)}</body>"
        )

    body = f"""<body name="{n}chassis" pos="0 0 {r:.12g}" sleep="never">
  <joint name="{n}x" type="slide" axis="1 0 0"/><joint name="{n}y" type="slide" axis="0 1 0"/>
  <joint name="{n}z" type="slide" axis="0 0 1"/><joint name="{n}yaw" type="hinge" axis="0 0 1"/>
  <inertial pos="{x_chassis:.12g} 0 0" mass="{m_chassis:.12g}"
    diaginertia="{izz:.12g} {izz:.12g} {izz:.12g}"/>
  <geom name="{n}chassis" type="box" pos="{vehicle.body_offset:.12g} 0 {box_z:.12g}"
    size="{0.5 * vehicle.length:.12g} {0.5 * vehicle.width:.12g} {hz:.12g}" mass="0"
    group="{body_group}" contype="{body_contype}" conaffinity="{body_conaffinity}"/>
  <site name="{n}drive" pos="0 0 0"/>
  {knuckle("left", hw)}{knuckle("right", -hw)}
  {wheel("wheel_rl", hw)}{wheel("wheel_rr", -hw)}
</body>"""
    force = vehicle.m * vehicle.a_max
    actuators = (
        f'<position name="{n}steer_left" joint="{n}steer_left" kp="{car.steer_kp:.12g}"/>'
        f'<position name="{n}steer_right" joint="{n}steer_right" kp="{car.steer_kp:.12g}"/>'
        f'<velocity name="{n}drive" site="{n}drive" gear="1 0 0 0 0 0" '
        f'kv="{vehicle.m * car.speed_gain:.12g}" forcerange="{-force:.12g} {force:.12g}"/>'
    )
    return body, actuators
