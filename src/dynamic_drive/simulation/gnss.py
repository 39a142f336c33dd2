"""A GNSS receiver on a mast: the fixes a robot's ``navsat/fix`` carries, from the antenna's true position.
ROS-free; time (s) is passed in.

Receivers, by ``gnss:=``, after the u-blox ZED-F9P data sheet (UBX-17051259): horizontal position accuracy
0.01 m CEP with RTK (fixed), 1.5 m CEP without corrections (PVT, "sps" here); navigation rate up to 20 Hz with
RTK. The data sheet gives no figure for an RTK *float* solution: 0.3 m CEP here is ours (between its RTK and
SBAS figures), as are the error's correlation time, the vertical error (twice the horizontal, the usual
geometry) and the latency, which it does not state either.

Each axis's error is a first-order Gauss-Markov bias (what multipath and the atmosphere make: slow) plus white
noise, splitting the axis's variance 64 / 36; a circular normal's CEP is 1.1774 sigma. The fix carries the
status and the covariance a driver gives it: the KumarRobotics ublox driver puts the receiver's own accuracy
estimate (hAcc, vAcc) on the diagonal (COVARIANCE_TYPE_DIAGONAL_KNOWN) and reports carrier-phase (RTK)
solutions as STATUS_GBAS_FIX, others as STATUS_FIX.
"""
import math
import random
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

from dynamic_drive.geodesy import LocalEnu

CEP_PER_SIGMA = 1.1774   # CEP of a circular normal distribution, in its per-axis sigmas
STATUS_FIX, STATUS_GBAS_FIX = 0, 2   # sensor_msgs/NavSatStatus


@dataclass(frozen=True)
class Receiver:
    """A receiver's error model and output: horizontal CEP (m), the bias's correlation time (s), fix rate (Hz),
    latency (s: from the instant measured to the fix's arrival; its stamp is the instant), status."""

    name: str
    horizontal_cep: float
    correlation_time: float
    rate: float
    latency: float
    status: int

    @property
    def sigma(self) -> float:
        """Per-axis horizontal standard deviation, m."""
        return self.horizontal_cep / CEP_PER_SIGMA


RECEIVERS: Dict[str, Receiver] = {
    "rtk": Receiver("rtk", 0.01, 10.0, 10.0, 0.05, STATUS_GBAS_FIX),
    "float": Receiver("float", 0.3, 30.0, 10.0, 0.05, STATUS_GBAS_FIX),
    "sps": Receiver("sps", 1.5, 120.0, 10.0, 0.05, STATUS_FIX),
}
GNSS_CHOICES = ("none",) + tuple(RECEIVERS)

# The simulated worlds' origin (Coimbra, where the thesis was written): latitude deg, longitude deg, altitude m.
WORLD_DATUM = (40.2069, -8.4254, 60.0)
BIAS_SHARE = 0.8   # of the per-axis sigma: the bias's (0.8^2 + 0.6^2 = 1)
VERTICAL_FACTOR = 2.0


@dataclass(frozen=True)
class Fix:
    """One fix: stamped at ``stamp`` (s), due at ``arrival`` (s); geodetic position (deg, deg, m); the
    covariance's diagonal (east, north, up variances, m^2), and the status."""

    stamp: float
    arrival: float
    latitude: float
    longitude: float
    altitude: float
    variances: Tuple[float, float, float]
    status: int


class GnssReceiver:
    """Fixes of ``receiver`` from the antenna's true ENU position (m) in a world whose origin is ``datum``."""

    def __init__(self, receiver: Receiver, datum: LocalEnu, seed: int = 0) -> None:
        self.receiver = receiver
        self.datum = datum
        self._rng = random.Random(seed)
        sigma = receiver.sigma
        self._bias_sigma = (BIAS_SHARE * sigma,) * 2 + (BIAS_SHARE * VERTICAL_FACTOR * sigma,)
        self._white_sigma = tuple(math.sqrt(1.0 - BIAS_SHARE ** 2) * s / BIAS_SHARE for s in self._bias_sigma)
        # The bias starts from its stationary distribution: no run begins with a perfect receiver.
        self._bias = [self._rng.gauss(0.0, s) for s in self._bias_sigma]
        self._last: Optional[float] = None

    def measure(self, now: float, east: float, north: float, up: float) -> Fix:
        """The fix of the instant ``now`` (s) for the antenna at (east, north, up) m."""
        tau, dt = self.receiver.correlation_time, 0.0 if self._last is None else max(0.0, now - self._last)
        self._last = now
        decay = math.exp(-dt / tau)
        for axis, sigma in enumerate(self._bias_sigma):
            innovation = sigma * math.sqrt(1.0 - decay * decay) * self._rng.gauss(0.0, 1.0)
            self._bias[axis] = decay * self._bias[axis] + innovation
        noisy = [value + bias + self._rng.gauss(0.0, white)
                 for value, bias, white in zip((east, north, up), self._bias, self._white_sigma)]
        latitude, longitude, altitude = self.datum.to_geodetic(*noisy)
        horizontal = self.receiver.sigma ** 2
        return Fix(now, now + self.receiver.latency, latitude, longitude, altitude,
                   (horizontal, horizontal, (VERTICAL_FACTOR ** 2) * horizontal), self.receiver.status)
