"""geodesy: a local ENU frame on WGS84."""
import math

import pytest

from dynamic_drive.geodesy import GeodesyError, LocalEnu, valid_position

COIMBRA = (40.2069, -8.4254, 60.0)


def test_enu_and_geodetic_are_inverse_and_metric():
    frame = LocalEnu(*COIMBRA)
    latitude, longitude, altitude = frame.to_geodetic(100.0, -50.0, 2.0)
    assert frame.to_enu(latitude, longitude, altitude) == pytest.approx((100.0, -50.0, 2.0), abs=1e-6)
    # One second of latitude is about 30.8 m at 40 deg (WGS84's meridian radius, not a sphere's 30.9 m).
    north = frame.to_enu(COIMBRA[0] + 1.0 / 3600.0, COIMBRA[1], COIMBRA[2])[1]
    assert north == pytest.approx(30.85, abs=0.02)
    east = frame.to_enu(COIMBRA[0], COIMBRA[1] + 1.0 / 3600.0, COIMBRA[2])[0]
    assert east == pytest.approx(30.85 * math.cos(math.radians(COIMBRA[0])), rel=0.01)


@pytest.mark.parametrize("position", [(91.0, 0.0, 0.0), (0.0, 180.5, 0.0), (math.nan, 0.0, 0.0), (0.0, 0.0, math.inf)])
def test_a_position_off_the_earth_is_refused(position):
    assert not valid_position(*position)
    with pytest.raises(GeodesyError):
        LocalEnu(*COIMBRA).to_enu(*position)
    with pytest.raises(GeodesyError):
        LocalEnu(*position)
