"""Geodetic positions and a local ENU frame (REP-103/105: x east, y north, z up, m) about a datum, on the WGS84
ellipsoid, by pymap3d (Debian's python3-pymap3d). ROS-free.

The simulator's world frame is such a frame about the world's datum (its receiver turns positions into fixes
with :meth:`LocalEnu.to_geodetic`); control2 makes one about the first accepted fix of a drive
(:meth:`LocalEnu.to_enu`)."""
import math
from typing import Tuple

import pymap3d

Vec = Tuple[float, float, float]


class GeodesyError(ValueError):
    """A latitude, longitude or altitude that is not a position on Earth."""


def valid_position(latitude: float, longitude: float, altitude: float) -> bool:
    """Finite, latitude within [-90, 90] deg and longitude within [-180, 180] deg."""
    return (all(math.isfinite(v) for v in (latitude, longitude, altitude)) and abs(latitude) <= 90.0
            and abs(longitude) <= 180.0)


class LocalEnu:
    """A local east-north-up frame whose origin is (``latitude`` deg, ``longitude`` deg, ``altitude`` m above
    the ellipsoid)."""

    def __init__(self, latitude: float, longitude: float, altitude: float) -> None:
        if not valid_position(latitude, longitude, altitude):
            raise GeodesyError("datum ({}, {}, {}) is not a position on Earth".format(latitude, longitude, altitude))
        self.datum = (latitude, longitude, altitude)

    def to_enu(self, latitude: float, longitude: float, altitude: float) -> Vec:
        """(east, north, up) m of a geodetic position."""
        if not valid_position(latitude, longitude, altitude):
            raise GeodesyError("({}, {}, {}) is not a position on Earth".format(latitude, longitude, altitude))
        e, n, u = pymap3d.geodetic2enu(latitude, longitude, altitude, *self.datum)
        return float(e), float(n), float(u)

    def to_geodetic(self, east: float, north: float, up: float) -> Vec:
        """(latitude deg, longitude deg, altitude m) of a point of the frame."""
        latitude, longitude, altitude = pymap3d.enu2geodetic(east, north, up, *self.datum)
        return float(latitude), float(longitude), float(altitude)
