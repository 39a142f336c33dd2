"""``navsat/fix``: the simulated receiver's fixes at the antenna (:mod:`~dynamic_drive.simulation.gnss`), each
held back by the receiver's latency and stamped with the instant it measured, as a receiver's driver stamps it;
in lockstep, also the count of fixes sent by each tick (:data:`~dynamic_drive.lockstep.FIX_COUNT_TOPIC`)."""
from typing import List, Optional

import rospy
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import NavSatFix, NavSatStatus

from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.geometry import rotate
from dynamic_drive.lockstep import FIX_COUNT_TOPIC, TickCounter
from dynamic_drive.nodes.sim.topics import ros_time
from dynamic_drive.simulation.gnss import RECEIVERS, WORLD_DATUM, Fix, GnssReceiver
from dynamic_drive.simulation.world import Simulation


class GnssOutput:
    """One receiver (``~gnss``: rtk, float or sps) and its latency queue."""

    def __init__(self, sim: Simulation, publisher: rospy.Publisher, receiver: str, lockstep: bool) -> None:
        self.sim, self.publisher = sim, publisher
        self.gnss = GnssReceiver(RECEIVERS[receiver], LocalEnu(*WORLD_DATUM), seed=sim.config.seed + 2)
        self.rate = self.gnss.receiver.rate   # Hz
        self.pending: List[Fix] = []   # measured, not yet arrived (the receiver's latency)
        self.published = 0
        # Lockstep: at each tick, how many fixes have gone out (x), stamped with the tick, so that control2 takes
        # the same fixes at the same tick in every run (a fix's own topic races the tick's inputs).
        self.count_pub: Optional[rospy.Publisher] = (
            rospy.Publisher(FIX_COUNT_TOPIC, PointStamped, queue_size=100, tcp_nodelay=True) if lockstep else None)

    def measure(self, now: float) -> None:
        """The receiver's fix of sim time ``now`` (s), from the antenna's true position (it moves with roll and
        pitch), kept until its latency has passed."""
        (x, y, z), q = self.sim.pose()
        arm = rotate(q, self.sim.robot.antenna_xyz)
        self.pending.append(self.gnss.measure(now, x + arm[0], y + arm[1], z + arm[2]))

    def publish_arrived(self, now: float) -> None:
        """navsat/fix: each fix whose latency has passed by ``now``."""
        while self.pending and self.pending[0].arrival <= now + TickCounter.SLACK:
            fix = self.pending.pop(0)
            msg = NavSatFix()
            msg.header.stamp, msg.header.frame_id = ros_time(fix.stamp), "navsat_link"
            msg.status.status, msg.status.service = fix.status, NavSatStatus.SERVICE_GPS
            msg.latitude, msg.longitude, msg.altitude = fix.latitude, fix.longitude, fix.altitude
            east, north, up = fix.variances
            msg.position_covariance = [east, 0.0, 0.0, 0.0, north, 0.0, 0.0, 0.0, up]
            msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
            self.publisher.publish(msg)
            self.published += 1

    def publish_count(self, now: float) -> None:
        """Lockstep, at the tick of ``now``: how many fixes have gone out by then."""
        if self.count_pub is not None:
            count = PointStamped()
            count.header.stamp, count.point.x = ros_time(now), float(self.published)
            self.count_pub.publish(count)
