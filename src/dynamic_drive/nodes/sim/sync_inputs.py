"""``~sync_topics``: topics whose header stamps the stepping loop follows, whatever their type (an AnyMsg
subscription reads the stamp straight from the serialized header)."""
import struct
import threading
from typing import Dict, List

import roslib.message
import rospy

from dynamic_drive.simulation.pacing import InputPacer


class SyncInputs:
    """The newest stamp (sim s) of each topic of ``~sync_topics``, heard into the loop's InputPacer."""

    def __init__(self, topics: List[str], arrived: threading.Condition, pacer: InputPacer) -> None:
        self.topics, self.arrived, self.pacer = topics, arrived, pacer
        self.header_checked: Dict[str, bool] = {}
        for topic in topics:
            rospy.Subscriber(topic, rospy.AnyMsg, self._on_message, callback_args=topic, queue_size=1,
                             tcp_nodelay=True)

    def _on_message(self, msg: rospy.AnyMsg, topic: str) -> None:
        # A std_msgs/Header first: uint32 seq, then the stamp as uint32 secs, uint32 nsecs (little endian).
        # AnyMsg keeps the serialized bytes in _buff (test/nodes/test_rospy_internals.py fails if rospy changes).
        if not self._has_header(msg, topic) or len(msg._buff) < 12:
            return
        secs, nsecs = struct.unpack_from("<II", msg._buff, 4)
        with self.arrived:
            self.pacer.heard(topic, secs + nsecs * 1e-9)
            self.arrived.notify()

    def _has_header(self, msg: rospy.AnyMsg, topic: str) -> bool:
        """Whether ``topic``'s type starts with a Header (checked once per topic; logged if not)."""
        known = self.header_checked.get(topic)
        if known is None:
            type_name = getattr(msg, "_connection_header", {}).get("type", "")
            cls = roslib.message.get_message_class(type_name) if type_name else None
            known = bool(cls is not None and getattr(cls, "_has_header", False))
            self.header_checked[topic] = known
            if not known:
                rospy.logerr("pybullet_sim: ~sync_topics: %s (%s) has no header stamp; not followed", topic,
                             type_name or "unknown type")
        return known

    def unheard(self) -> List[str]:
        """The topics not heard yet."""
        with self.arrived:
            return self.pacer.unheard(self.topics)

    def behind(self, now: float, slack: float) -> List[str]:
        """(Under the lock) the topics whose newest stamp is more than ``slack`` s short of ``now``."""
        return [t for t in self.topics if (self.pacer.latest(t) or -1.0) < now - slack]
