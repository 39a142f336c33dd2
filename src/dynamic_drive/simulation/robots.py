"""Robot descriptions for the simulator, and the URDF files made from them (urdf/*.urdf). ROS-free.

Frames (REP-103/105): ``base_link`` at the wheel-axle height in the middle of the robot, x forward, y left,
z up; ``imu_link`` fixed on it. Masses in kg, lengths in m.

* ``husky``: Clearpath Husky A200 as in its own description (46.034 kg chassis, wheel radius 0.1651 m,
  wheel separation 0.5708 m, wheelbase 0.512 m) -- not pybullet_data's husky.urdf, whose links are 1 kg
  placeholders (50 kg in all), whose wheel radius is 0.17775 m and whose IMU joint does not resolve.
Wheels are the description's: cylinders of the wheel radius and width on continuous joints, driven at the
commanded joint velocity with the description's torque limit (gazebo_ros_control's velocity interface, or
the Turtlebot's gazebo_ros_diff_drive), touching the ground through Bullet's own contacts with the friction
and contact softness the descriptions' ``<gazebo>`` blocks give (see world.Simulation). The chassis looks
like its box but collides as a grid of touching spheres inscribed in it (:func:`chassis_spheres`): Bullet
tests a box against every terrain triangle under its tilted bounding box, a quarter of each physics step on
a slope, although no campaign run ever put load on the chassis; a sphere clear of the ground costs next to
nothing, and the grid still catches a crest under the belly (tested: the robot is high-centred on a ridge
between its tracks).

* ``tracked``: a slope mower sized as the thesis's target machine, the Green Climber LV400 Pro (Table 1:
  1860 x 1570 x 1110 mm, 875 kg, 26.9 kW, work gradient up to 56 degrees), on two rubber tracks
  (:class:`TrackSpec`): each track one contact patch along its length, its surface driven at the track's
  speed the way Gazebo's tracked-vehicle plugins drive a belt (ODE: the contacts' surface motion along the
  track; Bullet: a belt link sliding along the track, docs/physics.md).

``python -m dynamic_drive.simulation.robots`` rewrites urdf/ (a test checks the files match).
"""
import math
import os
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

from dynamic_drive.simulation.sensors import HUSKY_IMU, SILENT_IMU, ImuNoise

# rad/s: the Turtlebot's yaw-rate bias, fitted to the thesis's Teleop drift on location 1 (Table 6) by
# `python -m dynamic_drive.campaign.calibration --fit-turtlebot3` (docs/worlds.md); no other cell was used.
TURTLEBOT3_TRACK_BIAS = 8.449e-4
# The tracked robot's rubber-on-ground friction: the least that holds the LV400 Pro on Table 1's 56 degrees.
TRACK_MU = math.tan(math.radians(56.0))


@dataclass(frozen=True)
class TrackSpec:
    """A rubber track on each side of a tracked robot (SI units). The robot's ``wheel_radius`` is the drive
    sprocket's pitch radius (track speed = sprocket rad/s x it; base_link at its height), ``wheel_width`` the
    track's width, ``wheel_separation`` the tracks' gauge (centre to centre), ``wheel_mass`` the mass of the
    part that moves with the belt, and ``friction`` the rubber's Coulomb coefficient along and across it."""

    contact_length: float   # m: the flat run on the ground, between the sprocket's and the idler's axles
    segments: int           # the belt's collision spheres are segments + 1, evenly along the flat run

    def support_x(self) -> Tuple[float, float]:
        """x of the contact patch's rear and front ends in base_link, m (where the robot tips over on a plane)."""
        return -self.contact_length / 2.0, self.contact_length / 2.0


@dataclass(frozen=True)
class RobotSpec:
    """Geometry, mass and drive limits of a skid-steered robot (SI units)."""

    name: str
    chassis_size: Tuple[float, float, float]   # box x, y, z, m
    chassis_offset_z: float                    # box centre above base_link, m
    chassis_mass: float                        # kg
    wheel_radius: float                        # m
    wheel_width: float                         # m
    wheel_mass: float                          # kg each
    wheel_x: Tuple[float, ...]                 # x of each wheel pair, m
    wheel_separation: float                    # distance between the left and right wheel (track) centres, m
    wheel_separation_multiplier: float         # diff_drive_controller's skid compensation
    imu_xyz: Tuple[float, float, float]        # imu_link in base_link, m
    max_wheel_torque: float                    # N m per wheel; inf: none (a velocity-controlled joint)
    imu: ImuNoise                              # the IMU plugin's error model, as the description sets it
    max_linear: float = 1.0                    # m/s
    max_linear_accel: float = 3.0              # m/s^2
    max_angular: float = 2.0                   # rad/s
    max_angular_accel: float = 6.0             # rad/s^2
    chassis_offset_x: float = 0.0              # box centre ahead of base_link, m
    # The chassis' centre of mass in base_link (m) and its inertia about it (ixx, ixy, ixz, iyy, iyz, izz; kg m^2);
    # None: the box's.
    chassis_com: Optional[Tuple[float, float, float]] = None
    chassis_inertia: Optional[Tuple[float, float, float, float, float, float]] = None
    casters: Tuple[Tuple[float, float, float, float], ...] = ()   # (x, y, z, radius) sliding contacts, m
    # Contacts, as the description's <gazebo> blocks set them (ODE: mu1 = mu2, the lower of the two surfaces'
    # mu is taken; stiffness kp N/m and damping kd N s/m combine as springs in series and dampers in parallel):
    # the wheels', and the base's own collision shapes' (chassis spheres and casters).
    friction: float = 1.0                      # the wheels' mu (the ground's is 1)
    wheel_kp: float = 1e12                     # SDF's default surface stiffness, N/m
    wheel_kd: float = 1.0                      # SDF's default surface damping, N s/m
    base_friction: float = 1.0
    base_kp: float = 1e12
    base_kd: float = 1.0
    # The wheels' first friction direction in their collision frame (SDF fdir1; None: none), and their contacts'
    # largest correcting speed m/s and penetration allowance m (SDF max_vel and min_depth: 0.01 and 0 unless the
    # description sets them). The ODE physics uses these; Bullet has no counterpart.
    wheel_fdir1: Optional[Tuple[float, float, float]] = (1.0, 0.0, 0.0)
    wheel_max_vel: float = 0.01
    wheel_min_depth: float = 0.0
    cmd_timeout: float = 0.25                  # s without cmd_vel after which the drive stops (inf: never)
    # rad/s of yaw rate from a speed-independent difference between the tracks; fitted, where a robot drifts
    # in the thesis without anything in its description to say why (docs/worlds.md)
    track_bias: float = 0.0
    # navsat_link (the GNSS antenna) in base_link, m; the origin where the description mounts none.
    antenna_xyz: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    # Tracks instead of wheels: one track a side, wheel_x (0.0,), driven as ``wheels()`` names them.
    track: Optional[TrackSpec] = None

    @property
    def total_mass(self) -> float:
        return self.chassis_mass + self.wheel_mass * 2 * len(self.wheel_x)

    def wheels(self) -> List[Tuple[str, float, float]]:
        """(joint name, x, y) of every wheel, or of each track's drive: left first (y > 0), front to back."""
        out = []
        for side, sign in (("left", 1.0), ("right", -1.0)):
            if self.track is not None:
                out.append((f"{side}_track", 0.0, sign * self.wheel_separation / 2.0))
                continue
            for index, x in enumerate(self.wheel_x):
                out.append((f"{side}_wheel_{index}", x, sign * self.wheel_separation / 2.0))
        return out

    def support_x(self) -> List[float]:
        """x in base_link of what the robot stands on, front to back: its axles, or its tracks' patch ends, and
        its casters (m)."""
        ends = list(self.track.support_x()) if self.track is not None else list(self.wheel_x)
        return ends + [caster[0] for caster in self.casters]


# husky_description's base_link is the middle of the bottom plate, its wheel axles 0.03282 m above it; ours is at
# the axle height. turtlebot3's base_link is 0.010 m above base_footprint, its axles 0.023 m above that.
HUSKY_AXLE = 0.03282
# The GNSS antenna on Husky's 510 mm sensor arch (husky_description accessories/sensor_arch.urdf.xacro: the
# arch's mount 0.51 m above its base), standing on the top plate (decorations.urdf.xacro: top_plate_joint at
# 0.0812 0 0.245 from the description's base_link, which is HUSKY_AXLE below ours).
HUSKY_ANTENNA = (0.0812, 0.0, 0.245 + 0.51 - HUSKY_AXLE)
TURTLEBOT3_AXLE = 0.023

ROBOTS: Dict[str, RobotSpec] = {
    # husky_description (urdf/husky.urdf.xacro, wheel.urdf.xacro) and husky_control/config/control.yaml: inertial
    # link 46.034 kg at (-0.00065, -0.085, 0.062) with its inertia; wheels 2.637 kg, r 0.1651 m, 0.1143 m wide,
    # wheelbase 0.512 m, track 0.5708 m; diff_drive_controller: separation multiplier 1.875, 1.0 m/s, 3 m/s^2,
    # 2 rad/s, 6 rad/s^2, cmd_vel_timeout 0.25 s. Wheels (wheel.urdf.xacro): mu1 = mu2 = 1.0, kp 1e7, kd 1.0,
    # fdir1 1 0 0, continuous joints without <limit> on the VelocityJointInterface, so gazebo_ros_control sets
    # ODE's fmax to an unlimited effort; the chassis has SDF's default surface. IMU: hector_gazebo_ros_imu
    # (sensors.HUSKY_IMU).
    "husky": RobotSpec(
        name="husky", chassis_size=(0.9874, 0.5709, 0.2), chassis_offset_z=0.06, chassis_mass=46.034,
        wheel_radius=0.1651, wheel_width=0.1143, wheel_mass=2.637, wheel_x=(0.256, -0.256),
        wheel_separation=0.5708, wheel_separation_multiplier=1.875, imu_xyz=(0.19, 0.0, 0.149),
        max_wheel_torque=math.inf, imu=HUSKY_IMU, chassis_com=(-0.00065, -0.085, 0.062 - HUSKY_AXLE),
        chassis_inertia=(0.6022, -0.02364, -0.1197, 1.7386, -0.001544, 2.0296), friction=1.0, wheel_kp=1e7,
        wheel_kd=1.0, antenna_xyz=HUSKY_ANTENNA),
    # turtlebot3_description (urdf/turtlebot3_waffle_pi.urdf.xacro and .gazebo.xacro): base 1.3729 kg with the
    # LDS 0.114 kg, box 0.266 x 0.266 x 0.094 m centred 0.064 m behind base_link; wheels 0.0285 kg, r 0.033 m,
    # 0.018 m wide, 0.287 m apart (gazebo_ros_diff_drive: no multiplier, wheel acceleration 1 m/s^2, torque
    # 10 N m, no cmd_vel timeout); two casters 0.177 m behind, 0.064 m aside, 1.5 mm clear of the ground; IMU
    # 0.068 m above base_link; wheels mu 0.1, kp 5e5, kd 10, fdir1 1 0 0, minDepth 0.001, maxVel 0.1, casters mu
    # 0.1, kp 1e6, kd 100 (the chassis never
    # touches the ground: the base's contacts are the casters'); gazebo_ros_imu with gaussianNoise 0 (no IMU
    # noise; its <imu><noise> block is not read by that plugin). Speed limits: turtlebot3_teleop's for the
    # Waffle (0.26 m/s, 1.82 rad/s). The thesis's Turtlebot drifted on flat ground (section 3; Table 6): its
    # track_bias is fitted to Table 6 (location 1 only).
    "turtlebot3": RobotSpec(
        name="turtlebot3", chassis_size=(0.266, 0.266, 0.094), chassis_offset_z=0.047 - TURTLEBOT3_AXLE,
        chassis_offset_x=-0.064, chassis_mass=1.3729 + 0.114, wheel_radius=0.033, wheel_width=0.018,
        wheel_mass=0.0285, wheel_x=(0.0,), wheel_separation=0.287, wheel_separation_multiplier=1.0,
        imu_xyz=(0.0, 0.0, 0.068 - TURTLEBOT3_AXLE), max_wheel_torque=10.0, imu=SILENT_IMU, max_linear=0.26,
        max_linear_accel=1.0,
        max_angular=1.82, max_angular_accel=2.0 * 1.0 / 0.287, chassis_com=(0.0, 0.0, -TURTLEBOT3_AXLE),
        chassis_inertia=(8.7002718e-03, -4.7576583e-05, 1.1160499e-04, 8.6195418e-03, -3.5422299e-06,
                         1.4612727e-02),
        casters=((-0.177, 0.064, -0.004 - TURTLEBOT3_AXLE, 0.0045), (-0.177, -0.064, -0.004 - TURTLEBOT3_AXLE, 0.0045)),
        friction=0.1, wheel_kp=5e5, wheel_kd=10.0, base_friction=0.1, base_kp=1e6, base_kd=100.0,
        wheel_max_vel=0.1, wheel_min_depth=0.001, cmd_timeout=math.inf, track_bias=TURTLEBOT3_TRACK_BIAS),
    # The Green Climber LV400 Pro as far as the thesis's Table 1 gives it: 1860 x 1570 x 1110 mm, 875 kg, 26.9 kW,
    # work gradient up to 56 degrees "at the maximum width". No description is published; the rest is ours:
    # - tracks 0.30 m wide at 1.27 m gauge: together Table 1's 1.57 m width; a 1.44 m flat run between sprocket
    #   and idler axles, each of 0.15 m pitch radius (1.74 m over the track, inside Table 1's 1.86 m);
    # - rubber on the ground at mu = tan 56 deg (TRACK_MU): the least that holds the machine on its rated
    #   gradient; each contact takes the lower of the two surfaces' mu, so on the worlds' ground (SDF's 1) the
    #   tracks grip at 1 and the machine holds up to 45 degrees;
    # - the centre of mass 0.40 m above the ground on the centre line: Table 1's 56 degrees at 1.27 m gauge needs
    #   it below 0.635 / tan 56 deg = 0.43 m (the rated gradient would tip it otherwise);
    # - the body between the tracks a box from 0.25 m above the ground to Table 1's 1.11 m (a track's top is
    #   0.30 m up): with less clearance the inspection world's crests between the tracks carried it;
    # - the drive unbounded (grip-limited, as Gazebo's tracked-vehicle plugins drive a belt): Table 1's 26.9 kW
    #   is more than the steepest rated climb at the top speed takes (875 kg x g x sin 56 deg x 1.6 m/s =
    #   11.4 kW);
    # - tracks' contact surface SDF's default (kp 1e12, kd 1), the Husky's IMU plugin; the IMU 0.45 m and the
    #   GNSS antenna on a 1 m mast above base_link (where the real machine carries them is not published);
    # - 1 kg of each track moves with its belt (Bullet's belt link); the rest of the 875 kg is the chassis'.
    "tracked": RobotSpec(
        name="tracked", chassis_size=(1.86, 0.95, 0.86), chassis_offset_z=0.25 + 0.43 - 0.15,
        chassis_mass=875.0 - 2 * 1.0,
        wheel_radius=0.15, wheel_width=0.30, wheel_mass=1.0, wheel_x=(0.0,), wheel_separation=1.27,
        wheel_separation_multiplier=1.5, imu_xyz=(0.0, 0.0, 0.45), max_wheel_torque=math.inf, imu=HUSKY_IMU,
        max_linear=1.6, max_angular=1.0, chassis_com=(0.0, 0.0, 0.40 - 0.15), friction=TRACK_MU, wheel_kp=1e12,
        wheel_kd=1.0, wheel_fdir1=None, antenna_xyz=(0.0, 0.0, 1.0),
        track=TrackSpec(contact_length=1.44, segments=12)),
}


Inertia = Tuple[float, float, float, float, float, float]   # ixx, ixy, ixz, iyy, iyz, izz; kg m^2


def chassis_com(spec: RobotSpec) -> Tuple[float, float, float]:
    """The chassis' centre of mass in base_link, m: the description's, or the box's centre."""
    return spec.chassis_com or (spec.chassis_offset_x, 0.0, spec.chassis_offset_z)


def chassis_inertia(spec: RobotSpec) -> Inertia:
    """The chassis' inertia about its centre of mass, base_link's axes: the description's, or its box's."""
    if spec.chassis_inertia is not None:
        return spec.chassis_inertia
    mass, (x, y, z) = spec.chassis_mass, spec.chassis_size
    return mass * (y * y + z * z) / 12.0, 0.0, 0.0, mass * (x * x + z * z) / 12.0, 0.0, mass * (x * x + y * y) / 12.0


def wheel_inertia(spec: RobotSpec) -> Inertia:
    """A wheel's inertia about its centre, its axle along y: a solid cylinder's; a track's belt: its box's."""
    r, w, m = spec.wheel_radius, spec.wheel_width, spec.wheel_mass
    if spec.track is not None:
        x, z = spec.track.contact_length + 2.0 * r, 2.0 * r
        return m * (w * w + z * z) / 12.0, 0.0, 0.0, m * (x * x + z * z) / 12.0, 0.0, m * (x * x + w * w) / 12.0
    across = m * (3 * r * r + w * w) / 12.0
    return across, 0.0, 0.0, m * r * r / 2.0, 0.0, across


def track_points(spec: RobotSpec) -> List[float]:
    """x in a track's frame (at the sprocket's axle height, in the middle of its length) of the spheres its belt
    collides as, m: ``segments`` + 1 of the sprocket's radius, evenly from the idler's axle to the sprocket's,
    so that the belt's bottom touches flat ground at as many points spread along its flat run and rounds its ends
    like the sprocket and the idler (a tracked robot's only)."""
    assert spec.track is not None, spec.name
    length, count = spec.track.contact_length, spec.track.segments
    return [-length / 2.0 + length * i / count for i in range(count + 1)]


def _inertia_xml(inertia: Inertia) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    return (f'<inertia ixx="{ixx:.6g}" ixy="{ixy:.6g}" ixz="{ixz:.6g}" iyy="{iyy:.6g}" iyz="{iyz:.6g}" '
            f'izz="{izz:.6g}"/>')


# Of the static tip-over angle, the part the tip-over guard allows (ours: a third kept for bumps and dynamics).
TILT_MARGIN = 2.0 / 3.0


def tip_over_angles(spec: RobotSpec) -> Tuple[float, float]:
    """(roll, pitch) in rad at which the whole robot's centre of mass (the chassis' and the wheels' at their
    axles) passes over the line its wheels and casters stand on, on the nearer side: the static tip-over angles
    on a plane. 0 where the centre of mass is over that line already."""
    wheels = spec.wheel_mass * len(spec.wheels())
    mass = spec.chassis_mass + wheels
    com = chassis_com(spec)
    x, y = spec.chassis_mass * com[0] / mass, spec.chassis_mass * com[1] / mass
    height = spec.wheel_radius + spec.chassis_mass * com[2] / mass   # above the ground
    supports = spec.support_x()
    roll = math.atan2(max(0.0, spec.wheel_separation / 2.0 - abs(y)), height)
    pitch = math.atan2(max(0.0, min(max(supports) - x, x - min(supports))), height)
    return roll, pitch


def tilt_limits(spec: RobotSpec) -> Tuple[float, float]:
    """The tip-over guard's (max_roll, max_pitch) for ``spec``, rad: TILT_MARGIN of its tip-over angles."""
    roll, pitch = tip_over_angles(spec)
    return TILT_MARGIN * roll, TILT_MARGIN * pitch


def chassis_spheres(spec: RobotSpec) -> List[Tuple[float, float, float, float]]:
    """(x, y, z, radius) in base_link of the spheres the chassis collides as, in m.

    Radius: half the box's smallest side. Centres on a grid over the box, inset by the radius, neighbours at most
    one diameter apart (so they touch or overlap), in as many layers as the height needs (one for both robots).
    """
    sizes = spec.chassis_size
    radius = min(sizes) / 2.0
    centre = (spec.chassis_offset_x, 0.0, spec.chassis_offset_z)
    axes = []
    for size, middle in zip(sizes, centre):
        span = size - 2.0 * radius
        count = int(math.ceil(span / (2.0 * radius) - 1e-9)) + 1
        axes.append([middle - span / 2.0 + span * i / max(count - 1, 1) for i in range(count)])
    return [(x, y, z, radius) for x in axes[0] for y in axes[1] for z in axes[2]]


def urdf_text(spec: RobotSpec) -> str:
    """The URDF of ``spec`` (inertias from the primitives)."""
    sx, sy, sz = spec.chassis_size
    r, w, m = spec.wheel_radius, spec.wheel_width, spec.wheel_mass
    box = (f'<origin xyz="{spec.chassis_offset_x:.4f} 0 {spec.chassis_offset_z:.4f}"/>'
           f'<geometry><box size="{sx} {sy} {sz}"/></geometry>')
    com = chassis_com(spec)
    lines = [
        '<?xml version="1.0"?>',
        "<!-- Generated by python -m dynamic_drive.simulation.robots; edit RobotSpec, not this file. -->",
        f'<robot name="{spec.name}">',
        '  <link name="base_link">',
        f'    <inertial><origin xyz="{com[0]:.5f} {com[1]:.5f} {com[2]:.5f}"/><mass value="{spec.chassis_mass:.4f}"/>'
        f"{_inertia_xml(chassis_inertia(spec))}</inertial>",
        f'    <visual>{box}<material name="yellow"><color rgba="0.9 0.75 0.1 1"/></material></visual>',
    ] + [
        f'    <collision><origin xyz="{x:.4f} {y:.4f} {z:.4f}"/><geometry><sphere radius="{radius:.4f}"/></geometry>'
        "</collision>" for x, y, z, radius in chassis_spheres(spec) + list(spec.casters)
    ] + [
        "  </link>",
        '  <link name="imu_link"><inertial><mass value="0.001"/>'
        '<inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial></link>',
        '  <joint name="imu_joint" type="fixed"><parent link="base_link"/><child link="imu_link"/>'
        '<origin xyz="{} {} {}" rpy="0 0 0"/></joint>'.format(*spec.imu_xyz),
    ]
    cylinder = f'<origin rpy="{math.pi / 2:.6f} 0 0"/><geometry><cylinder radius="{r}" length="{w}"/></geometry>'
    if spec.track is not None:
        return "\n".join(lines + _track_links(spec) + ["</robot>"]) + "\n"
    for joint, x, y in spec.wheels():
        link = joint.replace("_wheel_", "_wheel_link_")
        lines += [
            f'  <link name="{link}">',
            f'    <inertial><mass value="{m:.4f}"/>{_inertia_xml(wheel_inertia(spec))}</inertial>',
            f'    <visual>{cylinder}<material name="black"><color rgba="0.1 0.1 0.1 1"/></material></visual>',
            f'    <collision>{cylinder}</collision>',
            "  </link>",
            f'  <joint name="{joint}" type="continuous"><parent link="base_link"/><child link="{link}"/>'
            f'<origin xyz="{x} {y} 0"/><axis xyz="0 1 0"/></joint>',
        ]
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def _track_links(spec: RobotSpec) -> List[str]:
    """Each track a link on a prismatic joint along base_link's x (the belt that the simulator slides under the
    robot: docs/physics.md), colliding as :func:`track_points`' spheres."""
    r, w = spec.wheel_radius, spec.wheel_width
    collisions = [f'    <collision><origin xyz="{x:.4f} 0 0"/><geometry><sphere radius="{r}"/></geometry></collision>'
                  for x in track_points(spec)]
    run = spec.track.contact_length if spec.track is not None else 0.0
    lines = []
    for joint, x, y in spec.wheels():
        link = joint + "_link"
        lines += [
            f'  <link name="{link}">',
            f'    <inertial><mass value="{spec.wheel_mass:.4f}"/>{_inertia_xml(wheel_inertia(spec))}</inertial>',
            f'    <visual><geometry><box size="{run + 2 * r:.4f} {w} {2 * r}"/></geometry>'
            '<material name="black"><color rgba="0.1 0.1 0.1 1"/></material></visual>',
        ] + collisions + [
            "  </link>",
            f'  <joint name="{joint}" type="prismatic"><parent link="base_link"/><child link="{link}"/>'
            f'<origin xyz="{x} {y} 0"/><axis xyz="1 0 0"/>'
            '<limit lower="-1000" upper="1000" effort="1e9" velocity="100"/></joint>',
        ]
    return lines


def urdf_dir() -> str:
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "urdf"))


def urdf_path(name: str) -> str:
    """Path of urdf/NAME.urdf (source tree, or the installed package share)."""
    path = os.path.join(urdf_dir(), name + ".urdf")
    if os.path.exists(path):
        return path
    import rospkg
    return os.path.join(rospkg.RosPack().get_path("dynamic_drive"), "urdf", name + ".urdf")


def main(argv: Optional[List[str]] = None) -> None:
    del argv
    for name, spec in ROBOTS.items():
        path = os.path.join(urdf_dir(), name + ".urdf")
        with open(path, "w") as handle:
            handle.write(urdf_text(spec))
        print("wrote", path, f"({spec.total_mass:.1f} kg)")


if __name__ == "__main__":
    main()
