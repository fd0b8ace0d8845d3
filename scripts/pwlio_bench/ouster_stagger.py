#!/usr/bin/python3
"""A copy of a simulated Ouster recording whose organised clouds have row r (beam r) rolled by
r mod 4 columns: an experiment on what the peers' point_filter_num 4 keeps (docs/BENCHMARK.md,
"Ouster").

  ouster_stagger.py RECORDING OUTPUT

Keeping every 4th point of the row-major cloud then keeps, in row r, the columns = r mod 4
instead of the same columns in every row: azimuths staggered by a quarter of the kept spacing
from one beam to the next, as a real OS1-64's beam azimuth offsets (about +3.1, +0.9, -1.2,
-3.4 deg, repeating) make them (the simulator has none). Every point keeps its own x, y, z and
`t`; only its place in the row moves. meta.yaml, pointwise_lio.yaml and ground_truth.tum are
copied unchanged.
"""
import os
import shutil
import sys

import numpy as np
import rosbag

STAGGER_PERIOD = 4  # rows, the OS1-64's repeating beam azimuth offset pattern


def stagger(msg):
    """The cloud with row r rolled left by r mod STAGGER_PERIOD columns (in place)."""
    cells = np.frombuffer(msg.data, dtype=np.uint8).reshape(msg.height, msg.width,
                                                            msg.point_step).copy()
    for row in range(msg.height):
        cells[row] = np.roll(cells[row], -(row % STAGGER_PERIOD), axis=0)
    msg.data = cells.tobytes()
    return msg


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    src, dst = argv
    os.makedirs(dst, exist_ok=True)
    for name in ("meta.yaml", "pointwise_lio.yaml", "ground_truth.tum"):
        shutil.copy(os.path.join(src, name), dst)
    with rosbag.Bag(os.path.join(src, "data.bag")) as bag_in, \
            rosbag.Bag(os.path.join(dst, "data.bag"), "w") as bag_out:
        for topic, msg, stamp in bag_in.read_messages():
            if msg._type == "sensor_msgs/PointCloud2" and msg.height > 1:
                msg = stagger(msg)
            bag_out.write(topic, msg, stamp)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
