#!/usr/bin/python3
"""Records a nav_msgs/Odometry topic to a TUM file (header stamp, pose), one line per message;
with --clock-from T it instead publishes /clock from T on at real-time rate.

  odom_recorder.py --topic /Odometry --output odometry_raw.tum
  odom_recorder.py --clock-from 1030.0
  odom_recorder.py --check        (imports what it needs; exit 3 naming a missing package)

Runs as its own ROS node (sim time when /use_sim_time is set); the file is flushed per line,
so what it holds when the process is stopped (SIGINT) is every message received. The clock mode
runs after `rosbag play --clock` has ended: a node whose loop sleeps on a ros::Rate (FAST-LIO,
Point-LIO) would otherwise stop with the clock and never work off a backlog it built up on a
loaded machine.
"""
import argparse
import importlib
import sys

# The Python modules the recorder imports (nav_msgs.msg imports geometry_msgs, std_msgs and
# actionlib_msgs) and the Debian 12 package of each; scripts/setup installs them all.
IMPORTS = ("rospy", "std_msgs.msg", "geometry_msgs.msg", "actionlib_msgs.msg", "nav_msgs.msg",
           "rosgraph_msgs.msg")
DEBIAN_PACKAGES = {"rospy": "python3-rospy", "std_msgs": "python3-std-msgs",
                   "geometry_msgs": "python3-geometry-msgs",
                   "actionlib_msgs": "python3-actionlib-msgs", "nav_msgs": "python3-nav-msgs",
                   "rosgraph_msgs": "python3-rosgraph-msgs"}
MISSING_EXIT = 3


def missing_modules(imports=IMPORTS):
    """{missing top-level module: (Debian package, error text)} of the imports that fail; a
    module that fails because another is missing names that one (nav_msgs needs
    geometry_msgs, which Debian's python3-nav-msgs does not depend on)."""
    missing = {}
    for module in imports:
        try:
            importlib.import_module(module)
        except ImportError as e:
            top = (getattr(e, "name", None) or module).split(".")[0]
            missing.setdefault(top, (DEBIAN_PACKAGES.get(
                top, "the package that provides '{}'".format(top)), str(e)))
    return missing


def missing_text(missing):
    return "; ".join("Python module '{}' missing ({}): install the Debian package {}".format(
        top, err, pkg) for top, (pkg, err) in sorted(missing.items()))


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("--topic")
    p.add_argument("--output")
    p.add_argument("--clock-from", type=float, metavar="T")
    p.add_argument("--check", action="store_true")
    args = p.parse_args(argv)
    missing = missing_modules()
    if missing:
        print("odom_recorder: " + missing_text(missing), file=sys.stderr, flush=True)
        return MISSING_EXIT
    if args.check:
        return 0
    import rospy
    if args.clock_from is not None:
        return publish_clock(rospy, args.clock_from)
    from nav_msgs.msg import Odometry

    out = open(args.output, "w", encoding="utf-8", buffering=1)

    def callback(msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        out.write("{:.9f} {:.9f} {:.9f} {:.9f} {:.12f} {:.12f} {:.12f} {:.12f}\n".format(
            msg.header.stamp.to_sec(), p.x, p.y, p.z, q.x, q.y, q.z, q.w))

    rospy.init_node("pwlio_bench_odom_recorder", anonymous=True, disable_signals=False)
    rospy.Subscriber(args.topic, Odometry, callback, queue_size=10000, tcp_nodelay=True)
    rospy.spin()
    out.close()
    return 0


def publish_clock(rospy, t0, rate_hz=200.0):
    import time
    from rosgraph_msgs.msg import Clock
    rospy.init_node("pwlio_bench_clock", anonymous=True)
    pub = rospy.Publisher("/clock", Clock, queue_size=10)
    start = time.monotonic()
    while not rospy.is_shutdown():
        pub.publish(Clock(clock=rospy.Time.from_sec(t0 + time.monotonic() - start)))
        time.sleep(1.0 / rate_hz)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
