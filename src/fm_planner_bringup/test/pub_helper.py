"""Publisher process for the recorder/replayer tests (run as a script, real DDS).

1. publishes ``/latched_path`` (nav_msgs/Path, transient-local, depth 1) once and prints
   ``LATCHED`` - before any recorder runs;
2. waits until every stream topic has a subscriber (the recorder), then publishes
   ``--count`` messages per topic at ``--rate`` [Hz]: ``/chatter`` std_msgs/String,
   ``/pose`` geometry_msgs/PoseStamped, ``/obstacles`` fm_planner_msgs/ObstacleArray,
   ``/camera/image`` sensor_msgs/Image (best effort, small), ``/odom`` nav_msgs/Odometry;
3. only then creates ``/late`` (std_msgs/Int32), waits for the recorder to discover it,
   publishes ``--count`` messages; prints ``DONE {json counts}`` and idles until killed.
"""

import argparse
import json
import sys
import time

import rclpy
from fm_planner_msgs.msg import Obstacle, ObstacleArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from sensor_msgs.msg import Image
from std_msgs.msg import Int32, String

LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)


def make(kind: str, i: int):
    stamp_sec = 1000 + i
    if kind == 'chatter':
        return String(data=f'msg {i}')
    if kind == 'pose':
        m = PoseStamped()
        m.header.frame_id = 'map'
        m.header.stamp.sec = stamp_sec
        m.pose.position.x = float(i)
        m.pose.orientation.w = 1.0
        return m
    if kind == 'obstacles':
        m = ObstacleArray()
        m.header.frame_id = 'map'
        m.header.stamp.sec = stamp_sec
        for k in range(i % 3 + 1):
            o = Obstacle()
            o.id = f"o{k}"
            m.obstacles.append(o)
        return m
    if kind == 'image':
        m = Image(height=4, width=4, encoding='rgb8', step=12)
        m.header.stamp.sec = stamp_sec
        m.data = bytes([i % 256]) * 48
        return m
    if kind == 'odom':
        m = Odometry()
        m.header.frame_id = 'map'
        m.child_frame_id = 'base_link'
        m.pose.pose.position.y = float(i)
        return m
    raise ValueError(kind)


STREAMS = [('/chatter', String, 'chatter', RELIABLE),
           ('/pose', PoseStamped, 'pose', RELIABLE),
           ('/obstacles', ObstacleArray, 'obstacles', RELIABLE),
           ('/camera/image', Image, 'image', qos_profile_sensor_data),
           ('/odom', Odometry, 'odom', RELIABLE)]


def wait_subscribed(node, pubs, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if all(p.get_subscription_count() > 0 for p in pubs):
            time.sleep(0.5)  # let the reader side finish matching, too
            return True
        rclpy.spin_once(node, timeout_sec=0.05)
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--count', type=int, default=40)
    ap.add_argument('--rate', type=float, default=50.0)
    ap.add_argument('--timeout', type=float, default=30.0)
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node('pub_helper')
    latched = node.create_publisher(Path, '/latched_path', LATCHED)
    path = Path()
    path.header.frame_id = 'map'
    for k in range(3):
        p = PoseStamped()
        p.pose.position.x = float(k)
        path.poses.append(p)
    latched.publish(path)
    print('LATCHED', flush=True)

    pubs = [(node.create_publisher(t, name, q), kind, name) for name, t, kind, q in STREAMS]
    if not wait_subscribed(node, [p for p, _, _ in pubs], args.timeout):
        print('TIMEOUT waiting for subscribers', flush=True)
        return 1
    counts = {}
    for i in range(args.count):
        for pub, kind, name in pubs:
            pub.publish(make(kind, i))
            counts[name] = counts.get(name, 0) + 1
        time.sleep(1.0 / args.rate)

    late = node.create_publisher(Int32, '/late', RELIABLE)
    print('LATE_CREATED', flush=True)
    if not wait_subscribed(node, [late], args.timeout):
        print('TIMEOUT waiting for /late subscriber', flush=True)
        return 1
    for i in range(args.count):
        late.publish(Int32(data=i))
        time.sleep(1.0 / args.rate)
    counts['/late'] = args.count
    counts['/latched_path'] = 1
    time.sleep(0.5)  # reliable delivery of the tail
    print('DONE ' + json.dumps(counts), flush=True)
    try:
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.2)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
