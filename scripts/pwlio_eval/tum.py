"""TUM trajectory files: "timestamp tx ty tz qx qy qz qw" per line, '#' starts a comment.

Read the way evo reads them: whitespace-separated, exactly 8 numbers per pose line, the
quaternion stored x y z w. Poses are kept in file order.
"""
import numpy as np


class TrajectoryError(Exception):
    """A trajectory file that cannot be read or used; the message says why."""


class Trajectory:
    """Timestamps (s), positions (N x 3, m) and unit quaternions (N x 4, x y z w)."""

    def __init__(self, stamps, positions, quats_xyzw):
        self.stamps = np.asarray(stamps, dtype=float).reshape(-1)
        self.positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        q = np.asarray(quats_xyzw, dtype=float).reshape(-1, 4)
        norms = np.linalg.norm(q, axis=1, keepdims=True)
        if np.any(norms < 1e-9):
            raise TrajectoryError("a quaternion has zero norm")
        self.quats = q / norms
        if not (len(self.stamps) == len(self.positions) == len(self.quats)):
            raise TrajectoryError("stamps, positions and quaternions differ in length")

    def __len__(self):
        return len(self.stamps)

    def subset(self, ids):
        ids = np.asarray(ids, dtype=int)
        return Trajectory(self.stamps[ids], self.positions[ids], self.quats[ids])

    def rotations(self):
        """Rotation matrices R_world_body (N x 3 x 3) from the quaternions."""
        return quat_to_rot(self.quats)


def quat_to_rot(q_xyzw):
    q = np.asarray(q_xyzw, dtype=float).reshape(-1, 4)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r = np.empty((len(q), 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - z * w)
    r[:, 0, 2] = 2 * (x * z + y * w)
    r[:, 1, 0] = 2 * (x * y + z * w)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - x * w)
    r[:, 2, 0] = 2 * (x * z - y * w)
    r[:, 2, 1] = 2 * (y * z + x * w)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def rot_to_quat(r):
    """Rotation matrices (N x 3 x 3) to quaternions x y z w (w >= 0)."""
    r = np.asarray(r, dtype=float).reshape(-1, 3, 3)
    out = np.empty((len(r), 4))
    for i, m in enumerate(r):
        # Largest of w, x, y, z first for numerical stability.
        t = np.trace(m)
        cands = [t, m[0, 0], m[1, 1], m[2, 2]]
        k = int(np.argmax(cands))
        if k == 0:
            s = 2.0 * np.sqrt(1.0 + t)
            q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
        else:
            i0, i1, i2 = k - 1, k % 3, (k + 1) % 3
            s = 2.0 * np.sqrt(1.0 + m[i0, i0] - m[i1, i1] - m[i2, i2])
            v = np.empty(3)
            v[i0] = s / 4
            v[i1] = (m[i1, i0] + m[i0, i1]) / s
            v[i2] = (m[i2, i0] + m[i0, i2]) / s
            q = [v[0], v[1], v[2], (m[i2, i1] - m[i1, i2]) / s]
        q = np.asarray(q)
        out[i] = q if q[3] >= 0 else -q
    return out


def read_tum(path):
    """Reads a TUM file; raises TrajectoryError naming the file and line on bad content."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            lines = f.readlines()
    except (OSError, UnicodeDecodeError) as e:
        raise TrajectoryError("cannot read trajectory file '{}': {}".format(path, e)) from e
    rows = []
    for number, line in enumerate(lines, start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        fields = text.split()
        if len(fields) != 8:
            raise TrajectoryError(
                "{}:{}: expected 8 values 'timestamp tx ty tz qx qy qz qw', found {}".format(
                    path, number, len(fields)))
        try:
            rows.append([float(v) for v in fields])
        except ValueError as e:
            raise TrajectoryError("{}:{}: not a number: {}".format(path, number, e)) from e
    if not rows:
        raise TrajectoryError("trajectory file '{}' holds no poses".format(path))
    mat = np.array(rows)
    if not np.all(np.isfinite(mat)):
        raise TrajectoryError("trajectory file '{}' holds non-finite values".format(path))
    try:
        return Trajectory(mat[:, 0], mat[:, 1:4], mat[:, 4:8])
    except TrajectoryError as e:
        raise TrajectoryError("{}: {}".format(path, e)) from e


def write_tum(path, traj):
    with open(path, "w", encoding="utf-8") as f:
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for t, p, q in zip(traj.stamps, traj.positions, traj.quats):
            f.write("%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n" % (t, *p, *q))
