"""The mission's GNSS gate (coverage.fix_gate): it drives only on fixes at least as good as asked, and fresh."""
import pytest

from dynamic_drive.coverage.fix_gate import FixGate


def test_without_a_requirement_it_always_drives():
    assert FixGate("none", 1.0).ok(5.0)


def test_an_rtk_requirement_waits_for_an_rtk_fix_and_stops_when_it_degrades_or_goes_quiet():
    gate = FixGate("gbas", 1.0)
    assert not gate.ok(0.0) and gate.describe(0.0) == "no GNSS fix yet"
    gate.on_fix(2, 1.0)
    assert gate.ok(1.5)
    gate.on_fix(1, 2.0)   # a float solution
    assert not gate.ok(2.0) and "below" in gate.describe(2.0)
    gate.on_fix(2, 3.0)
    assert gate.ok(3.9) and not gate.ok(4.1) and "no GNSS fix for" in gate.describe(4.1)


def test_an_unknown_requirement_is_refused_by_name():
    with pytest.raises(ValueError, match="min_fix 'rtk'"):
        FixGate("rtk", 1.0)
