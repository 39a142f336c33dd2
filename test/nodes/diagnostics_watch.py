"""The latest /diagnostics status of each name, kept by one subscriber for the checker's whole run.

Several nodes publish /diagnostics at 1 Hz on the same sim-time second. A fresh ``rospy.wait_for_message`` per
look connects anew, takes whichever array comes first and disconnects: it can keep taking one node's array and
missing another's that follows it by milliseconds, look after look. One subscriber held from the start sees all.
"""
import threading
import time
from typing import Dict, Optional

import rospy
from diagnostic_msgs.msg import DiagnosticArray


class DiagnosticsWatch:
    def __init__(self) -> None:
        self._lock = threading.Condition()
        self._latest: Dict[str, Dict[str, str]] = {}
        self._sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_array, queue_size=50)

    def _on_array(self, array: DiagnosticArray) -> None:
        with self._lock:
            for status in array.status:
                self._latest[status.name] = {item.key: item.value for item in status.values}
            self._lock.notify_all()

    def values(self, name_part: str, timeout: float, key: Optional[str] = None) -> Dict[str, str]:
        """The key/values of the first status whose name contains ``name_part`` (and, if given, has ``key``),
        waiting up to ``timeout`` wall seconds; AssertionError naming what was seen if none comes."""
        deadline = time.monotonic() + timeout
        with self._lock:
            while True:
                for name, values in self._latest.items():
                    if name_part in name and (key is None or key in values):
                        return dict(values)
                left = deadline - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    raise AssertionError("no {!r} status on /diagnostics{} (seen: {})".format(
                        name_part, "" if key is None else " with " + repr(key), sorted(self._latest)))
                self._lock.wait(min(left, 0.5))
