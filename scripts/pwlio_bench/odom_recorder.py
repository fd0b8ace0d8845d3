#!/usr/bin/python3
"""Records a nav_msgs/Odometry topic to a TUM file (header stamp, pose), one line per message.

  odom_recorder.py --topic /Odometry --output odometry_raw.tum

Runs as its own ROS node (sim time when /use_sim_time is set); the file is flushed per line,
so what it holds when the process is stopped (SIGINT) is every message received.
"""
import argparse
import sys


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("--topic", required=True)
    p.add_argument("--output", required=True)
    args = p.parse_args(argv)
    import rospy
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


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
