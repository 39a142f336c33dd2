"""What a campaign runs: the grid of runs of each campaign kind (``--quick``, ``--full``, ``--thesis``, ``--poses``,
``--speed-policies``, ``--sweeps``, ``--all``), and the message rates they run at. ROS-free.
"""
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

from dynamic_drive.campaign.thesis import CODE, TELEOP_COLUMN, THESIS_LOCATIONS, THESIS_START, thesis_along
from dynamic_drive.control.speed_policy import SPEED_POLICIES, SpeedPolicyConfig
from dynamic_drive.geometry import Line
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.terrain import load_world
from dynamic_drive.teleop import DRIVERS, TELEOP

# Message rates of the campaign's runs, Hz (sim time), as sim.launch args. Flat out, every message costs the
# graph CPU time in several Python processes, and at the nodes' defaults messaging dominated the campaign's time.
# 25 Hz is still 2.5 times the thesis's own rate (its euler_angles republished at 10 Hz), and /clock at the
# control rate still gives control2's timer every tick (rospy timers wake on /clock). docs/campaign.md compares
# the two sets.
CAMPAIGN_RATES = {"imu_rate": 25.0, "control_rate": 25.0, "odom_rate": 25.0, "clock_rate": 25.0}
NODE_DEFAULT_RATES = {"imu_rate": 50.0, "control_rate": 50.0, "odom_rate": 50.0, "clock_rate": 100.0}
CAMPAIGN_KINDS = ("quick", "full", "thesis", "sweeps", "poses", "policies", "all")
# Where control2's position comes from in a run (sim.launch's args for each): the Husky's EKF odometry, GNSS fixes
# of a receiver (docs/pose_sources.md), RTK without the mast's tilt correction, and the simulator's ground truth
# (no robot has it: for comparison only). A Teleop run has none ("").
POSE_SOURCES: Dict[str, Dict[str, str]] = {
    "odom": {"pose_source": "odom"},
    "gnss-rtk": {"pose_source": "gnss", "gnss": "rtk"},
    "gnss-rtk-untilted": {"pose_source": "gnss", "gnss": "rtk", "gnss_tilt_correction": "false"},
    "gnss-float": {"pose_source": "gnss", "gnss": "float"},
    # sps's sigma (1.27 m) is above control2's default ~gnss_max_sigma: accepted here, to show what it gives.
    "gnss-sps": {"pose_source": "gnss", "gnss": "sps", "gnss_max_sigma": "5.0"},
    "ground_truth": {"pose_source": "ground_truth"},
}
DEFAULT_POSE_SOURCE = "odom"
POSE_LOCATIONS = ("location2", "location3", "location4")   # --poses and --speed-policies: the slopes
POLICY_POSE_SOURCE = "gnss-rtk"   # --speed-policies: line mode on RTK with tilt correction, as issue 28 asks
QUICK_POSE_SOURCE = "gnss-rtk"    # --quick's second line run on the inspection slopes: line mode's best pose source
QUICK_RTK_LOCATIONS = ("location3", "location4")
DEFAULT_SPEED_POLICY, TERRAIN_POLICY = SPEED_POLICIES
SWEEP_GAINS = (0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7)        # thesis Fig 5.4
SWEEP_DEADBANDS = tuple(10.0 ** -exponent for exponent in range(2, 10))   # thesis Fig 5.5: 1e-2 .. 1e-9
SWEEP_MODES = ("listing", "thesis")   # the sweeps run what Annex B did, and our reading of chapter 4
# m a thesis-grid run drives past the thesis's final along its start line (the simulator's end_settle follows):
# enough for its reading there to lie between samples of the drive (25 Hz, at most 1 m/s: 4 cm apart), and
# short of the farm gate at location 2, which the thesis's runs stopped in front of (test_grid).
THESIS_READ_MARGIN = 0.25
QUICK_SPEEDS = {"location1": 0.25, "location2": 1.0718, "location3": 1.0718, "location4": 1.0718}


@dataclass
class RunSpec:
    """One run: who drives (Teleop or a control2 mode) which robot where, how fast and how far."""

    world: str
    location: str
    robot: str
    driver: str           # one of DRIVERS
    speed: float          # m/s, signed: negative = reverse (location 3)
    repeat: int
    seed: int
    distance: float       # m along the start line
    params: Dict[str, float] = field(default_factory=dict)   # node parameters that differ from their defaults
    sweep: str = ""       # the parameter a tuning sweep varies ("gain", "deadband"); "" for the grid
    start: Optional[Line] = None   # (x, y, yaw) instead of the location's pose: the thesis's column's
    pose_source: str = DEFAULT_POSE_SOURCE   # a key of POSE_SOURCES ("" for Teleop, which has no controller)
    speed_policy: str = DEFAULT_SPEED_POLICY   # control2's ~speed_policy ("" for Teleop)

    def __post_init__(self) -> None:
        if self.driver == TELEOP:
            object.__setattr__(self, "pose_source", "")
            object.__setattr__(self, "speed_policy", "")

    @property
    def name(self) -> str:
        extra = "_{}_{:g}".format(self.sweep, self.sweep_value) if self.sweep else ""
        if self.pose_source not in ("", DEFAULT_POSE_SOURCE):
            extra += "_" + self.pose_source
        if self.speed_policy not in ("", DEFAULT_SPEED_POLICY):
            extra += "_" + self.speed_policy
        if self.start is not None:   # a thesis cell's own start pose, not the location's
            extra += "_thesis_start"
        return "{}_{}_{}_{}_{:.4f}_r{}{}".format(self.world, self.location, self.robot, self.driver,
                                                abs(self.speed), self.repeat, extra)

    @property
    def sweep_value(self) -> float:
        return self.params[self.sweep] if self.sweep else float("nan")

    @property
    def drive_time(self) -> float:
        """s to drive the distance at the speed the robot can reach (under the terrain policy: the slowest it
        may go, its default ~min_speed), plus its acceleration ramp."""
        robot = ROBOTS[self.robot]
        speed = min(abs(self.speed), robot.max_linear)
        if self.speed_policy == TERRAIN_POLICY:
            speed = min(speed, SpeedPolicyConfig().min_speed)
        return self.distance / speed + speed / (2.0 * robot.max_linear_accel)


def seed_changes_course(run: RunSpec) -> bool:
    """Whether another seed could drive ``run`` elsewhere. The simulator draws three things from a run's seed: its
    robot's IMU errors (each description's: none for the Turtlebot3), the traction noise (only where a run asks
    for it, as ``--seeds`` does) and the GNSS fixes' errors. A Teleop run reads no sensor; control2 reads the
    IMU (euler_angles, and the EKF odometry's heading) and the fixes only with a GNSS pose source. Where no seeded
    error reaches what drives the robot, a lockstep run of another seed is the same run bit for bit."""
    if run.params.get("traction_noise", 0.0) or any(name.startswith("imu_") for name in run.params):
        return True
    if run.driver == TELEOP:
        return False
    return not ROBOTS[run.robot].imu.silent or POSE_SOURCES[run.pose_source].get("pose_source") == "gnss"


def grid(kind: str, robot: str, seed: int, lockstep: bool = True) -> List[RunSpec]:
    """The runs of a campaign kind (CAMPAIGN_KINDS; all: every kind but quick). ``robot``: every run's robot;
    "" = the thesis's at each location (the Turtlebot on location 1, the Husky elsewhere). A cell's repeats run
    with seeds ``seed``, ``seed + 1``, ...; in ``lockstep``, a repeat that no seed can change
    (:func:`seed_changes_course`) would only replay its first, and is left out. Free running, every repeat runs:
    its timing varies it, as Gazebo's did the thesis's."""
    if kind not in CAMPAIGN_KINDS:
        raise ValueError("campaign kind {!r}: one of {}".format(kind, ", ".join(CAMPAIGN_KINDS)))
    runs: List[RunSpec] = []

    def add(location: str, speeds: Sequence[float], repeats: int, drivers: Sequence[str], robot_name: str = "",
            thesis_starts: bool = False, pose_source: str = DEFAULT_POSE_SOURCE,
            speed_policy: str = DEFAULT_SPEED_POLICY) -> None:
        world, thesis_robot, _, _ = THESIS_LOCATIONS[location]
        loc = load_world(world).locations[location]
        for speed in speeds:
            for repeat in range(repeats):
                for driver in drivers:
                    column = TELEOP_COLUMN if driver == TELEOP else CODE
                    start = THESIS_START[location][speed][column] if thesis_starts else None
                    # From the thesis's pose, a run goes on past the thesis's final, to be read there.
                    distance = (abs(thesis_along(location, speed, column)) + THESIS_READ_MARGIN if thesis_starts
                                else loc.distance)
                    run = RunSpec(world, location, robot_name or robot or thesis_robot, driver, loc.sign * speed,
                                  repeat, seed + repeat, distance, start=start, pose_source=pose_source,
                                  speed_policy=speed_policy)
                    if repeat == 0 or not lockstep or seed_changes_course(run):
                        runs.append(run)

    if kind == "quick":
        # On the inspection slopes, line mode also with the pose a line-holding robot has there (RTK GNSS with
        # tilt correction) in place of the listing, which the thesis's own grid (--thesis) runs on every cell:
        # as many runs as every mode everywhere, so that make demo takes no longer for it.
        for location, speed in QUICK_SPEEDS.items():
            on_rtk = location in QUICK_RTK_LOCATIONS
            add(location, (speed,), 1, tuple(d for d in DRIVERS if not (on_rtk and d == "listing")))
            if on_rtk:
                add(location, (speed,), 1, ("line",), pose_source=QUICK_POSE_SOURCE)
    if kind in ("full", "all"):
        for location, (_, _, speeds, repeats) in THESIS_LOCATIONS.items():
            add(location, speeds, repeats, ("thesis", TELEOP))
            add(location, speeds if location == "location1" else (1.0718,), 1, ("pid", "line", "listing"))
        for location in ("location3", "location4"):
            add(location, (1.0718,), 1, DRIVERS, robot_name="tracked")
    if kind in ("thesis", "all"):
        # The thesis's grid exactly: each column's start pose, its speeds and repeats, Code as Annex B ran
        # (listing) and Teleop; then our modes once on the same cells, from the Code column's pose.
        for location, (_, _, speeds, repeats) in THESIS_LOCATIONS.items():
            add(location, speeds, repeats, ("listing", TELEOP), thesis_starts=True)
            add(location, speeds, 1, ("thesis", "pid", "line"), thesis_starts=True)
    if kind in ("poses", "all"):
        # line mode with each pose source on the slopes, from the thesis's Code start poses at its middle speed.
        for location in POSE_LOCATIONS:
            for source in POSE_SOURCES:
                add(location, (1.0718,), 1, ("line",), thesis_starts=True, pose_source=source)
    if kind in ("policies", "all"):
        # line mode on RTK with each speed policy on the slopes, from the same cells as --poses (whose RTK run is
        # the constant policy's: run once when both are asked for).
        for location in POSE_LOCATIONS:
            for policy in SPEED_POLICIES:
                add(location, (1.0718,), 1, ("line",), thesis_starts=True, pose_source=POLICY_POSE_SOURCE,
                    speed_policy=policy)
    if kind in ("sweeps", "all"):
        world, thesis_robot, _, _ = THESIS_LOCATIONS["location1"]
        loc = load_world(world).locations["location1"]
        for mode in SWEEP_MODES:
            for name, values in (("gain", SWEEP_GAINS), ("deadband", SWEEP_DEADBANDS)):
                for value in values:
                    runs.append(RunSpec(world, "location1", robot or thesis_robot, mode, 0.25, 0, seed, loc.distance,
                                        params={name: value}, sweep=name))
    # The same run asked for by two kinds (--all) runs once; two different runs must not share a bag.
    unique: Dict[str, RunSpec] = {}
    for run in runs:
        if unique.setdefault(run.name, run) != run:
            raise ValueError("two different runs named {}: {} and {}".format(run.name, unique[run.name], run))
    return list(unique.values())


def rates_text(rates: Dict[str, float]) -> str:
    """The rates in words, for help texts and report headers."""
    return ("IMU {imu_rate:g} Hz, control {control_rate:g} Hz, odometry {odom_rate:g} Hz, "
            "/clock {clock_rate:g} Hz".format(**rates))
