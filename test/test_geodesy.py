"""geodesy: a local ENU frame on WGS84."""
import math
import random
import subprocess
import sys

import pytest

from dynamic_drive.geodesy import GeodesyError, LocalEnu, ecef_to_geodetic, geodetic_to_ecef, valid_position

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


def test_the_frame_agrees_with_pymap3d_to_nanometres():
    """pymap3d (Debian's python3-pymap3d) is the reference: every conversion within 1e-8 m and 1e-12 deg of pymap3d's,
    over random datums and points up to 5 km away, at every latitude but the poles'."""
    pymap3d = pytest.importorskip("pymap3d")
    rng = random.Random(0)
    for _ in range(2000):
        datum = (rng.uniform(-89.9, 89.9), rng.uniform(-180.0, 180.0), rng.uniform(-100.0, 5000.0))
        point = (rng.uniform(-5000.0, 5000.0), rng.uniform(-5000.0, 5000.0), rng.uniform(-200.0, 200.0))
        frame = LocalEnu(*datum)
        geodetic = frame.to_geodetic(*point)
        expected = pymap3d.enu2geodetic(*point, *datum)
        assert geodetic[0] == pytest.approx(float(expected[0]), abs=1e-12)
        assert math.remainder(geodetic[1] - float(expected[1]), 360.0) == pytest.approx(0.0, abs=1e-12)
        assert geodetic[2] == pytest.approx(float(expected[2]), abs=1e-8)
        assert frame.to_enu(*geodetic) == pytest.approx([float(v) for v in pymap3d.geodetic2enu(*geodetic, *datum)],
                                                         abs=1e-8)
        assert frame.to_enu(*geodetic) == pytest.approx(point, abs=1e-8)


@pytest.mark.parametrize("latitude", [90.0, -90.0, 0.0, 45.0])
def test_ecef_and_back_at_the_poles_and_the_equator(latitude):
    assert ecef_to_geodetic(*geodetic_to_ecef(latitude, 10.0, 123.0)) == pytest.approx((latitude, 10.0, 123.0),
                                                                                       abs=1e-9)


def test_the_conversions_do_not_use_numpy():
    """numpy's float64 trigonometry depends on the CPU (its AVX-512 kernels differ in the last bits from the C
    library's): geodesy must give the same bits on every host, so it must not reach numpy, even through a
    library. Run with numpy unimportable, the module gives exactly what it gives here."""
    frame = LocalEnu(*COIMBRA)
    here = frame.to_geodetic(123.456, -78.9, 1.5) + frame.to_enu(40.2070, -8.4250, 61.0)
    code = ("import sys; sys.modules['numpy'] = None\n"
            "from dynamic_drive.geodesy import LocalEnu\n"
            "f = LocalEnu(*{!r})\n"
            "print(repr(f.to_geodetic(123.456, -78.9, 1.5) + f.to_enu(40.2070, -8.4250, 61.0)))".format(COIMBRA))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == repr(here)
