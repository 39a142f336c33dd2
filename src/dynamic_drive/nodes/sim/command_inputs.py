"""The commands the simulated robot executes: ``cmd_vel`` (geometry_msgs/Twist) free running, or in lockstep the
driving node's command of each tick (geometry_msgs/TwistStamped on :data:`~dynamic_drive.lockstep.COMMAND_TOPIC`)."""
import threading
from typing import Optional

import rospy
from geometry_msgs.msg import Twist, TwistStamped

from dynamic_drive.lockstep import COMMAND_TOPIC, Command, StampedCommands
from dynamic_drive.simulation.pacing import InputPacer
from dynamic_drive.simulation.world import Simulation


class CommandInput:
    """Free running: the newest ``cmd_vel``, executed from the next step on."""

    def __init__(self, sim: Simulation, arrived: threading.Condition, pacer: InputPacer) -> None:
        """``arrived``: the stepping loop's condition, notified under its lock; ``pacer`` hears ``cmd_vel``."""
        self.sim, self.arrived, self.pacer = sim, arrived, pacer
        self.pending: Optional[Command] = None
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1, tcp_nodelay=True)

    def _on_cmd_vel(self, msg: Twist) -> None:
        with self.arrived:
            self.pending = (msg.linear.x, msg.angular.z)
            self.pacer.heard("cmd_vel", self.sim.time)
            self.arrived.notify()

    def take(self) -> Optional[Command]:
        """The command heard since the last call, if any."""
        if self.pending is None:   # peeked without the lock: most steps have no new command
            return None
        with self.arrived:
            command, self.pending = self.pending, None
        return command


class StampedCommandInput:
    """Lockstep: the driving node's commands, by the tick they were computed at."""

    def __init__(self, arrived: threading.Condition) -> None:
        self.arrived = arrived
        self.commands = StampedCommands()
        rospy.Subscriber(COMMAND_TOPIC, TwistStamped, self._on_stamped_cmd, queue_size=100, tcp_nodelay=True)

    def _on_stamped_cmd(self, msg: TwistStamped) -> None:
        with self.arrived:
            self.commands.heard(msg.header.stamp.to_nsec(), (msg.twist.linear.x, msg.twist.angular.z))
            self.arrived.notify()

    def any_heard(self) -> bool:
        """Whether the driving node has said its first word (its hello, stamped 0)."""
        with self.arrived:
            return self.commands.any_heard()

    def take(self, tick_ns: int) -> Optional[Command]:
        """(Under the lock) the command of the tick at ``tick_ns`` if it has arrived."""
        return self.commands.take(tick_ns)
