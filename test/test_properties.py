"""Property-based tests (hypothesis): for arbitrary float inputs the cores' outputs stay finite and bounded."""
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from dynamic_drive.heading_control import StraightLineController, default_config
from dynamic_drive.orientation import OrientationFilter

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
TIME = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


# derandomize: the same examples on every run, so CI is reproducible; new seeds are explored locally with
# --hypothesis-seed=random.
@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.lists(st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, TIME, ANY_FLOAT, ANY_FLOAT),
                min_size=1, max_size=30))
def test_orientation_outputs_are_finite_angles(messages):
    core = OrientationFilter()
    for x, y, z, w, cov0, now, lin, ang in messages:
        core.on_cmd_vel(lin, ang, now)
        out = core.on_imu(x, y, z, w, cov0, now)
        if out is not None:
            for angle in (out.roll, out.pitch, out.yaw, out.yaw_initial):
                assert math.isfinite(angle) and abs(angle) <= math.pi + 1e-12


MODES = st.sampled_from(["thesis", "pid", "line"])
SPEED = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
MAX_ANGULAR = st.floats(min_value=0.01, max_value=10.0)


# derandomize: the same examples on every run, so CI is reproducible; new seeds are explored locally with
# --hypothesis-seed=random.
@settings(max_examples=300, deadline=None, derandomize=True)
@given(MODES, SPEED, MAX_ANGULAR,
       st.lists(st.tuples(st.sampled_from(["euler", "odom", "yaw0", "step", "e_stop"]), ANY_FLOAT, ANY_FLOAT,
                          ANY_FLOAT, st.floats(min_value=-0.05, max_value=0.5)), min_size=1, max_size=60))
def test_control_commands_are_finite_and_bounded(mode, speed, max_angular, inputs):
    ctrl = StraightLineController(default_config(mode=mode, speed=speed, max_angular=max_angular))
    now = 0.0
    for kind, a, b, c, dt in inputs:
        now += dt           # time mostly forward, sometimes back
        if kind == "euler":
            ctrl.on_euler(a, b, c, now)
        elif kind == "odom":
            ctrl.on_odom(a, b, now)
        elif kind == "yaw0":
            ctrl.set_yaw_initial(a)
        elif kind == "e_stop":
            ctrl.set_e_stop(bool(a == a and a > 0))
        out = ctrl.step(now)
        assert math.isfinite(out.linear) and math.isfinite(out.angular)
        assert abs(out.angular) <= max_angular + 1e-12
        assert abs(out.linear) <= abs(speed) + 1e-12
        assert out.linear in (0.0, speed)


def test_huge_finite_angles_do_not_overflow():
    """Found by hypothesis: yaw = 1.8e308 against yaw_initial = -1.8e308 overflowed the difference to inf."""
    for mode in ("thesis", "pid", "line"):
        ctrl = StraightLineController(default_config(mode=mode, speed=0.5))
        ctrl.set_yaw_initial(-1.7976931348623157e308)
        ctrl.on_euler(0.0, 0.0, 1.7976931348623157e308, 0.0)
        ctrl.on_odom(0.0, 0.0, 0.0)
        for k in range(3):
            out = ctrl.step(0.02 * k)
            assert math.isfinite(out.angular) and abs(out.angular) <= 1.0
