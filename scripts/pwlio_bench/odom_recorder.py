#!/usr/bin/python3
"""Records a nav_msgs/Odometry topic to a TUM file (header stamp, pose), one line per message;
with --clock-from T it instead publishes /clock from T on at real-time rate.

  odom_recorder.py --topic /Odometry --output odometry_raw.tum
  odom_recorder.py --clock-from 1030.0

Runs as its own ROS node (sim time when /use_sim_time is set); the file is flushed per line,
so what it holds when the process is stopped (SIGINT) is every message received. The clock mode
runs after `rosbag play --clock` has ended: a node whose loop sleeps on a ros::Rate (FAST-LIO,
Point-LIO) would otherwise stop with the clock and never work off a backlog it built up on a
loaded machine.
"""
import argparse
import sys


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("--topic")
    p.add_argument("--output")
    p.add_argument("--clock-from", type=float, metavar="T")
    args = p.parse_args(argv)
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
