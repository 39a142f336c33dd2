"""The simulated GNSS receiver (simulation.gnss): its errors are the named receiver's, in size and in time."""
import dataclasses
import math
import statistics

import pytest

from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.simulation.gnss import (
    CEP_PER_SIGMA,
    RECEIVERS,
    STATUS_FIX,
    STATUS_GBAS_FIX,
    WORLD_DATUM,
    GnssReceiver,
)

DATUM = LocalEnu(*WORLD_DATUM)


def errors(name, seconds=3600.0, seed=1, correlation_time=None):
    receiver = RECEIVERS[name]
    if correlation_time is not None:
        receiver = dataclasses.replace(receiver, correlation_time=correlation_time)
    gnss = GnssReceiver(receiver, DATUM, seed=seed)
    found = []
    for k in range(int(seconds * receiver.rate)):
        now = k / receiver.rate
        fix = gnss.measure(now, 10.0, 20.0, 1.0)
        e, n, _ = DATUM.to_enu(fix.latitude, fix.longitude, fix.altitude)
        found.append((e - 10.0, n - 20.0, fix))
    return found


@pytest.mark.parametrize("name", sorted(RECEIVERS))
def test_the_horizontal_error_has_the_receivers_cep(name):
    # Over many correlation times the radial error's median is the CEP (the data sheet's figure), within 20 %
    # (a short correlation time here, so that a few thousand fixes span many).
    found = errors(name, seconds=200.0, seed=3, correlation_time=1.0)
    radial = statistics.median(math.hypot(e, n) for e, n, _ in found)
    assert radial == pytest.approx(RECEIVERS[name].horizontal_cep, rel=0.2)


def test_the_error_is_correlated_over_its_time_constant():
    found = errors("sps", seconds=600.0)
    east = [e for e, _, _ in found]
    step = int(RECEIVERS["sps"].rate)   # one second apart
    pairs = list(zip(east, east[step:]))
    mean = statistics.fmean(east)
    covariance = statistics.fmean((a - mean) * (b - mean) for a, b in pairs)
    assert covariance / statistics.pvariance(east) > 0.5   # white noise alone would give about 0


def test_the_fix_carries_the_drivers_status_covariance_and_latency():
    rtk = errors("rtk", seconds=1.0)[0][2]
    sps = errors("sps", seconds=1.0)[0][2]
    assert (rtk.status, sps.status) == (STATUS_GBAS_FIX, STATUS_FIX)
    sigma = RECEIVERS["rtk"].horizontal_cep / CEP_PER_SIGMA
    assert rtk.variances[:2] == pytest.approx((sigma ** 2, sigma ** 2))
    assert rtk.arrival - rtk.stamp == RECEIVERS["rtk"].latency > 0.0
