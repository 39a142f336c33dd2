"""What a campaign runs: the grid of runs of ``--quick``, ``--full``, ``--sweeps`` and ``--all``, and the message
rates they run at. ROS-free.
"""
from dataclasses import dataclass, field
from typing import Dict, List, Sequence

from dynamic_drive.campaign.thesis import SPEEDS_EMPTY_WORLD, SPEEDS_SLOPES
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
LOCATIONS = (("empty", "location1"), ("agriculture", "location2"), ("inspection", "location3"),
             ("inspection", "location4"))
CAMPAIGN_KINDS = ("quick", "full", "sweeps", "all")
SWEEP_GAINS = (0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7)        # thesis Fig 5.4
SWEEP_DEADBANDS = tuple(10.0 ** -exponent for exponent in range(2, 10))   # thesis Fig 5.5: 1e-2 .. 1e-9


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

    @property
    def name(self) -> str:
        extra = "_{}_{:g}".format(self.sweep, self.sweep_value) if self.sweep else ""
        return "{}_{}_{}_{}_{:.4f}_r{}{}".format(self.world, self.location, self.robot, self.driver,
                                                abs(self.speed), self.repeat, extra)

    @property
    def sweep_value(self) -> float:
        return self.params[self.sweep] if self.sweep else float("nan")

    @property
    def drive_time(self) -> float:
        """s to drive the distance, plus the time lost to the drive controller's acceleration ramp."""
        return self.distance / abs(self.speed) + abs(self.speed) / (2.0 * ROBOTS[self.robot].max_linear_accel)


def grid(kind: str, robot: str, seed: int) -> List[RunSpec]:
    """The runs of --quick, --full, --sweeps or --all (full and sweeps)."""
    if kind not in CAMPAIGN_KINDS:
        raise ValueError("campaign kind {!r}: one of {}".format(kind, ", ".join(CAMPAIGN_KINDS)))
    runs: List[RunSpec] = []

    def add(world: str, location: str, speeds: Sequence[float], repeats: int, drivers: Sequence[str],
            robot_name: str = robot) -> None:
        loc = load_world(world).locations[location]
        for speed in speeds:
            for repeat in range(repeats):
                for driver in drivers:
                    runs.append(RunSpec(world, location, robot_name, driver, loc.sign * speed, repeat,
                                        seed + repeat, loc.distance))

    if kind == "quick":
        add("empty", "location1", (0.25,), 1, DRIVERS)
        for world, location in LOCATIONS[1:]:
            add(world, location, (1.0718,), 1, DRIVERS)
    elif kind in ("full", "all"):
        add("empty", "location1", SPEEDS_EMPTY_WORLD, 3, ("thesis", TELEOP))
        add("empty", "location1", SPEEDS_EMPTY_WORLD, 1, ("pid", "line"))
        for world, location in LOCATIONS[1:]:
            add(world, location, SPEEDS_SLOPES, 2, ("thesis", TELEOP))
            add(world, location, (1.0718,), 1, ("pid", "line"))
        for world, location in LOCATIONS[2:]:
            add(world, location, (1.0718,), 1, DRIVERS, robot_name="tracked")
    if kind in ("sweeps", "all"):
        loc = load_world("empty").locations["location1"]
        for name, values in (("gain", SWEEP_GAINS), ("deadband", SWEEP_DEADBANDS)):
            for value in values:
                runs.append(RunSpec("empty", "location1", robot, "thesis", 0.25, 0, seed, loc.distance,
                                    params={name: value}, sweep=name))
    return runs


def rates_text(rates: Dict[str, float]) -> str:
    """The rates in words, for help texts and report headers."""
    return ("IMU {imu_rate:g} Hz, control {control_rate:g} Hz, odometry {odom_rate:g} Hz, "
            "/clock {clock_rate:g} Hz".format(**rates))
