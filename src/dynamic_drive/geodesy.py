"""Geodetic positions and a local ENU frame (REP-103/105: x east, y north, z up, m) about a datum, on the WGS84
ellipsoid, in Python's ``math`` only. ROS-free.

The simulator's world frame is such a frame about the world's datum (its receiver turns positions into fixes
with :meth:`LocalEnu.to_geodetic`); control2 makes one about the first accepted fix of a drive
(:meth:`LocalEnu.to_enu`).

Why not pymap3d (which the tests keep as the reference): it computes with numpy's float64 sine, cosine and
arctangent when numpy is installed, and numpy picks their implementation by the CPU it runs on (SVML's on
AVX-512), so the same fix had other last bits on another host, and a lockstep run with GNSS, which amplifies
them, was not the same run there. ``math`` calls the C library's, as the rest of the runs' Python does (whose
odometry runs repeated to the last digit across those hosts).
"""
import math
from typing import Tuple

Vec = Tuple[float, float, float]

WGS84_A = 6378137.0                 # m, semi-major axis
WGS84_F = 1.0 / 298.257223563       # flattening
WGS84_B = WGS84_A * (1.0 - WGS84_F)  # m, semi-minor axis
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)  # first eccentricity squared
# Latitude iterations of ecef_to_geodetic: each shrinks the error by about e^2 (0.0067) from Bowring's start,
# which is within a few 1e-10 rad near the surface; a fixed count keeps the result a function of its input.
LATITUDE_ITERATIONS = 4


class GeodesyError(ValueError):
    """A latitude, longitude or altitude that is not a position on Earth."""


def valid_position(latitude: float, longitude: float, altitude: float) -> bool:
    """Finite, latitude within [-90, 90] deg and longitude within [-180, 180] deg."""
    return (all(math.isfinite(v) for v in (latitude, longitude, altitude)) and abs(latitude) <= 90.0
            and abs(longitude) <= 180.0)


def geodetic_to_ecef(latitude: float, longitude: float, altitude: float) -> Vec:
    """Earth-centred, Earth-fixed (x, y, z) m of a geodetic position (deg, deg, m above the ellipsoid)."""
    phi, lam = math.radians(latitude), math.radians(longitude)
    sin_phi, cos_phi = math.sin(phi), math.cos(phi)
    normal = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sin_phi * sin_phi)   # prime vertical radius, m
    return ((normal + altitude) * cos_phi * math.cos(lam), (normal + altitude) * cos_phi * math.sin(lam),
            (normal * (1.0 - WGS84_E2) + altitude) * sin_phi)


def ecef_to_geodetic(x: float, y: float, z: float) -> Vec:
    """(latitude deg, longitude deg, altitude m above the ellipsoid) of an ECEF point (m), away from the
    Earth's centre."""
    p = math.hypot(x, y)
    # Bowring's start (from the parametric latitude of the point), then fixed-point steps of the latitude.
    theta = math.atan2(z * WGS84_A, p * WGS84_B)
    second_e2 = WGS84_E2 / (1.0 - WGS84_E2)
    phi = math.atan2(z + second_e2 * WGS84_B * math.sin(theta) ** 3, p - WGS84_E2 * WGS84_A * math.cos(theta) ** 3)
    for _ in range(LATITUDE_ITERATIONS):
        sin_phi = math.sin(phi)
        normal = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sin_phi ** 2)
        phi = math.atan2(z + WGS84_E2 * normal * sin_phi, p)
    sin_phi, cos_phi = math.sin(phi), math.cos(phi)
    normal = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sin_phi * sin_phi)
    # The better conditioned of the two heights: from the equatorial distance away from the poles, else from z.
    if abs(cos_phi) > 0.5:
        altitude = p / cos_phi - normal
    else:
        altitude = z / sin_phi - normal * (1.0 - WGS84_E2)
    return math.degrees(phi), math.degrees(math.atan2(y, x)), altitude


class LocalEnu:
    """A local east-north-up frame whose origin is (``latitude`` deg, ``longitude`` deg, ``altitude`` m above
    the ellipsoid)."""

    def __init__(self, latitude: float, longitude: float, altitude: float) -> None:
        if not valid_position(latitude, longitude, altitude):
            raise GeodesyError("datum ({}, {}, {}) is not a position on Earth".format(latitude, longitude, altitude))
        self.datum = (latitude, longitude, altitude)
        self._origin = geodetic_to_ecef(latitude, longitude, altitude)
        phi, lam = math.radians(latitude), math.radians(longitude)
        self._sin_phi, self._cos_phi = math.sin(phi), math.cos(phi)
        self._sin_lam, self._cos_lam = math.sin(lam), math.cos(lam)

    def to_enu(self, latitude: float, longitude: float, altitude: float) -> Vec:
        """(east, north, up) m of a geodetic position."""
        if not valid_position(latitude, longitude, altitude):
            raise GeodesyError("({}, {}, {}) is not a position on Earth".format(latitude, longitude, altitude))
        x, y, z = geodetic_to_ecef(latitude, longitude, altitude)
        dx, dy, dz = x - self._origin[0], y - self._origin[1], z - self._origin[2]
        sp, cp, sl, cl = self._sin_phi, self._cos_phi, self._sin_lam, self._cos_lam
        horizontal = cl * dx + sl * dy   # towards the datum's meridian, in the equatorial plane
        return -sl * dx + cl * dy, -sp * horizontal + cp * dz, cp * horizontal + sp * dz

    def to_geodetic(self, east: float, north: float, up: float) -> Vec:
        """(latitude deg, longitude deg, altitude m) of a point of the frame."""
        sp, cp, sl, cl = self._sin_phi, self._cos_phi, self._sin_lam, self._cos_lam
        horizontal = -sp * north + cp * up
        x = self._origin[0] + cl * horizontal - sl * east
        y = self._origin[1] + sl * horizontal + cl * east
        z = self._origin[2] + cp * north + sp * up
        return ecef_to_geodetic(x, y, z)
