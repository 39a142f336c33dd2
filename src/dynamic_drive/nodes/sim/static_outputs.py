"""What the simulator says once: the sensors' mounts on ``/tf_static``, the start pose on ``~start_pose`` and the
terrain for rviz on ``~terrain`` (all latched)."""
import threading
from typing import Callable, Tuple

import rospy
from geometry_msgs.msg import Point, PoseStamped, TransformStamped
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from dynamic_drive.geometry import yaw_from_quaternion
from dynamic_drive.markers import terrain_triangles
from dynamic_drive.simulation.world import Simulation

TERRAIN_COLOUR = (0.45, 0.55, 0.35, 1.0)   # ~terrain's RGBA: grass


class _OnSubscribe(rospy.SubscribeListener):
    """Calls ``action`` when a subscriber connects (each time; the action decides whether to act)."""

    def __init__(self, action: Callable[[], None]) -> None:
        super().__init__()
        self.action = action

    def peer_subscribe(self, topic_name: str, topic_publish: Callable, peer_publish: Callable) -> None:
        self.action()


class StaticOutputs:
    """The mounts, the start pose and the terrain, each published once and latched."""

    def __init__(self, sim: Simulation, base_frame: str, imu_frame: str) -> None:
        self.sim = sim
        self.tf_static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.start_pub = rospy.Publisher("~start_pose", PoseStamped, queue_size=1, latch=True)
        self._publish_mounts(base_frame, imu_frame)
        self.start_pose, self.start_pose_z = self._publish_start_pose()
        self.lock = threading.Lock()
        self.terrain_published = False
        self.terrain_pub = rospy.Publisher("~terrain", Marker, queue_size=1, latch=True,
                                           subscriber_listener=_OnSubscribe(self._publish_terrain))

    def _publish_mounts(self, base_frame: str, imu_frame: str) -> None:
        """/tf_static: the IMU's mount on the robot, fixed and unrotated (what euler_angles needs to turn an
        imu_link orientation into base_link's), and the GNSS antenna's (its lever arm, for control2)."""
        mounts = []
        robot = self.sim.robot
        for child, xyz in ((imu_frame, robot.imu_xyz), ("navsat_link", robot.antenna_xyz)):
            mount = TransformStamped()
            mount.header.stamp = rospy.Time(0)
            mount.header.frame_id, mount.child_frame_id = base_frame, child
            t = mount.transform.translation
            t.x, t.y, t.z = xyz
            mount.transform.rotation.w = 1.0
            mounts.append(mount)
        self.tf_static_pub.publish(TFMessage(mounts))

    def _publish_start_pose(self) -> Tuple[Tuple[float, float, float], float]:
        """~start_pose (frame world); returns the start's (x, y, yaw) (m, rad) and its height (m: odom's in the
        world)."""
        pose = PoseStamped()
        pose.header.frame_id = "world"
        (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z), q = self.sim.pose()
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        self.start_pub.publish(pose)
        return (pose.pose.position.x, pose.pose.position.y, yaw_from_quaternion(*q)), pose.pose.position.z

    def _publish_terrain(self) -> None:
        """~terrain, once, when rviz first subscribes: a few hundred thousand points take a while."""
        with self.lock:
            if self.terrain_published:
                return
            self.terrain_published = True
        terrain = self.sim.terrain
        triangles = terrain_triangles(terrain.xs, terrain.ys, terrain.heights,
                                      None if terrain.mesh is None else terrain.mesh.triangles)
        marker = Marker()
        marker.header.frame_id = "world"
        marker.ns, marker.id, marker.type, marker.action = "terrain", 0, Marker.TRIANGLE_LIST, Marker.ADD
        marker.pose.orientation.w = 1.0
        marker.scale.x = marker.scale.y = marker.scale.z = 1.0
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = TERRAIN_COLOUR
        marker.points = [Point(float(x), float(y), float(z)) for x, y, z in triangles.reshape(-1, 3)]
        self.terrain_pub.publish(marker)
        rospy.loginfo("pybullet_sim: ~terrain published (%d triangles)", len(triangles))
