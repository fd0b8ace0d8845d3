"""The peers (Point-LIO, FAST-LIO2, DLIO): where they are built, and their parameters for a
recording, generated as a user would write them.

A peer's parameters = its own shipped sensor config (config/<sensor>.yaml) and the <param>s of
its shipped launch file for that sensor, with only what a user knows of the setup replaced:
topics, LiDAR type / message layout, scan lines, time-field unit, scan and IMU rates, the nominal
extrinsic (pointwise_lio.yaml), the accelerometer unit and the datasheet ranges. Noise and
tuning parameters stay the peer's shipped values. Nothing here needs a peer installed: the
shipped files are passed in as dicts (`shipped_config`) by the caller that read them.
"""
import copy
import os
import subprocess
import xml.etree.ElementTree as ET

import yaml

from .sensor import G_STANDARD

TIME_UNIT_CODE = {"s": 0, "ms": 1, "us": 2, "ns": 3}  # FAST-LIO / Point-LIO timestamp_unit


class Unsupported(Exception):
    """The peer cannot read this recording as its upstream code stands (the reason says why)."""


def hku_extrinsic(setup):
    """FAST-LIO / Point-LIO: extrinsic_T / extrinsic_R are the LiDAR's pose in the IMU frame
    (p_imu = R p_lidar + T, R row-major), i.e. T_imu_lidar as it is."""
    return ([float(x) for x in setup.p_imu_lidar],
            [float(x) for row in setup.R_imu_lidar for x in row])


def dlio_extrinsic(setup):
    """DLIO: baselink2lidar is T_baselink_lidar (p_base = R p_lidar + t, R row-major) and
    baselink2imu T_baselink_imu. With base_link = the IMU frame, baselink2imu is the identity
    and baselink2lidar is T_imu_lidar, so DLIO's odometry is the IMU frame's pose."""
    t, r = hku_extrinsic(setup)
    return {"baselink2imu": {"t": [0.0, 0.0, 0.0], "R": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                                                          0.0, 0.0, 1.0]},
            "baselink2lidar": {"t": t, "R": r}}


def set_param(d, path, value):
    """Sets d['a']['b'] for path 'a/b' (dicts created on the way)."""
    _set(d, path, value)


def _set(d, path, value):
    keys = path.split("/")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    d[keys[-1]] = value


def _get(d, path, default=None):
    for k in path.split("/"):
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def _apply(params, changes):
    for path, value in changes.items():
        _set(params, path, value)
    return params


class Peer:
    """One peer: its package, executable, shipped files per LiDAR kind and generated params."""
    name = ""            # column label
    key = ""             # --peers name
    package = ""
    executable = ""
    node_name = ""
    odom_topic = ""
    odom_frame = ""      # what its odometry pose is of (T_world_<frame>)
    T_imu_body = None    # body frame of the odometry in the IMU frame; None = the IMU frame

    def shipped_files(self, setup):
        """(config file, launch file) relative to the package source, or raises Unsupported."""
        raise NotImplementedError

    def params(self, setup, shipped_config, launch_params):
        """(full parameter dict, dict of the changed keys 'a/b' -> value)."""
        raise NotImplementedError

    def launch_xml(self, params_file, setup):
        raise NotImplementedError


class _HkuPeer(Peer):
    """FAST-LIO2 and Point-LIO share the preprocess options and the extrinsic convention."""
    lidar_types = {}     # cloud_kind -> preprocess/lidar_type
    configs = {}         # cloud_kind -> (config, launch) file names
    time_diff_key = ""

    def _kind(self, setup):
        if setup.cloud_kind not in self.lidar_types:
            raise Unsupported("{} reads no {} ({}): its preprocess handles {}".format(
                self.name, setup.cloud_kind, setup.message_type,
                ", ".join(sorted(self.lidar_types))))
        return setup.cloud_kind

    def shipped_files(self, setup):
        kind = self._kind(setup)
        files = self.configs[kind]
        if isinstance(files, dict):  # per LiDAR model, '' = the default
            files = files.get(setup.lidar_model, files[""])
        return files

    def _common_changes(self, setup):
        t, r = hku_extrinsic(setup)
        kind = self._kind(setup)
        changes = {
            "common/lid_topic": setup.lidar_topic, "common/imu_topic": setup.imu_topic,
            self.time_diff_key: -setup.lidar_time_offset_s,  # LiDAR clock minus IMU clock
            "preprocess/lidar_type": self.lidar_types[kind],
            "preprocess/scan_line": setup.rings,
            "preprocess/scan_rate": int(round(1.0 / setup.scan_period_s)),
            "mapping/extrinsic_est_en": False,
            "mapping/extrinsic_T": t, "mapping/extrinsic_R": r,
        }
        if setup.time_unit and kind != "livox_custom":
            changes["preprocess/timestamp_unit"] = TIME_UNIT_CODE[setup.time_unit]
        return changes

    def params(self, setup, shipped_config, launch_params):
        params = copy.deepcopy(shipped_config)
        for k, v in launch_params.items():
            _set(params, k, v)
        changes = self._common_changes(setup)
        changes.update(self._own_changes(setup))
        changes = {k: v for k, v in changes.items() if _get(params, k, object()) != v}
        return _apply(params, changes), changes

    def _own_changes(self, setup):
        return {}


class FastLio(_HkuPeer):
    name, key, package = "FAST-LIO2", "fast_lio", "fast_lio"
    executable, node_name, odom_topic = "fastlio_mapping", "laserMapping", "/Odometry"
    odom_frame = "body = the IMU (state of the IMU in camera_init)"
    lidar_types = {"livox_custom": 1, "velodyne": 2, "ouster": 3}
    configs = {"livox_custom": {"livox_mid360": ("config/mid360.yaml",
                                                 "launch/mapping_mid360.launch"),
                                "": ("config/avia.yaml", "launch/mapping_avia.launch")},
               "velodyne": ("config/velodyne.yaml", "launch/mapping_velodyne.launch"),
               "ouster": ("config/ouster64.yaml", "launch/mapping_ouster64.launch")}
    time_diff_key = "common/time_offset_lidar_to_imu"

    def _own_changes(self, setup):
        # FAST-LIO scales the accelerometer by its norm at rest, so the unit needs no option.
        # Saving every scan to a PCD on exit (shipped on) is output, not odometry: off.
        return {"pcd_save/pcd_save_en": False}

    def launch_xml(self, params_file, setup):
        return ("<launch>\n  <rosparam command=\"load\" file=\"{}\"/>\n"
                "  <node pkg=\"fast_lio\" type=\"fastlio_mapping\" name=\"laserMapping\" "
                "output=\"screen\"/>\n</launch>\n").format(params_file)


class PointLio(_HkuPeer):
    name, key, package = "Point-LIO", "point_lio", "point_lio"
    executable, node_name, odom_topic = "pointlio_mapping", "laserMapping", "/aft_mapped_to_init"
    odom_frame = "body = the IMU (state of the IMU in camera_init)"
    lidar_types = {"livox_custom": 1, "velodyne": 2, "ouster": 3, "hesai": 4}
    configs = {"livox_custom": ("config/avia.yaml", "launch/mapping_avia.launch"),
               "velodyne": ("config/velody16.yaml", "launch/mapping_velody16.launch"),
               "hesai": ("config/velody16.yaml", "launch/mapping_velody16.launch"),
               "ouster": ("config/ouster64.yaml", "launch/mapping_ouster64.launch")}
    time_diff_key = "common/time_diff_lidar_to_imu"

    def _own_changes(self, setup):
        unit = G_STANDARD if setup.accel_in_g else 1.0  # m/s^2 per IMU unit
        return {
            "mapping/acc_norm": 1.0 if setup.accel_in_g else 9.81,
            "mapping/satu_acc": round(setup.accel_range_m_s2 / unit, 6),  # in the IMU's unit
            "mapping/satu_gyro": setup.gyro_range_rad_s,
            "mapping/imu_time_inte": round(1.0 / setup.imu_rate_hz, 9),
            "mapping/lidar_time_inte": setup.scan_period_s,
        }

    def launch_xml(self, params_file, setup):
        return ("<launch>\n  <node pkg=\"point_lio\" type=\"pointlio_mapping\" "
                "name=\"laserMapping\" output=\"screen\">\n"
                "    <rosparam command=\"load\" file=\"{}\"/>\n  </node>\n</launch>\n").format(
                    params_file)


class Dlio(Peer):
    name, key, package = "DLIO", "dlio", "direct_lidar_inertial_odometry"
    executable, node_name = "dlio_odom_node", "dlio_odom"
    odom_topic = "/robot/dlio/odom_node/odom"
    odom_frame = "base_link = the IMU (baselink2imu = identity)"
    kinds = ("ouster", "velodyne", "hesai", "livox_pc2")

    def shipped_files(self, setup):
        if setup.cloud_kind not in self.kinds:
            raise Unsupported("DLIO (master) reads sensor_msgs/PointCloud2 only, not {} (its "
                              "feature/livox-support branch reads livox_ros_driver2 CustomMsg)"
                              .format(setup.message_type))
        if setup.accel_in_g:
            raise Unsupported("DLIO reads the accelerometer in m/s^2 only (no unit option; its "
                              "scale matrix is used only without its IMU calibration, which "
                              "also levels the start)")
        return ("cfg/dlio.yaml", "cfg/params.yaml"), "launch/dlio.launch"

    def params(self, setup, shipped_config, launch_params):
        params = copy.deepcopy(shipped_config)
        ext = dlio_extrinsic(setup)
        changes = {"dlio/extrinsics/baselink2imu/t": ext["baselink2imu"]["t"],
                   "dlio/extrinsics/baselink2imu/R": ext["baselink2imu"]["R"],
                   "dlio/extrinsics/baselink2lidar/t": ext["baselink2lidar"]["t"],
                   "dlio/extrinsics/baselink2lidar/R": ext["baselink2lidar"]["R"]}
        changes.update(self._calibration_time(setup, params))
        changes = {k: v for k, v in changes.items() if _get(params, k, object()) != v}
        return _apply(params, changes), changes

    CALIBRATION_TIME = "dlio/odom/imu/calibration/time"

    def _calibration_time(self, setup, params):
        """DLIO averages the IMU over its first calibration/time seconds (shipped 3 s) as if the
        sensor were at rest (gyro bias, accel bias, gravity direction): a recording that starts
        still for less gets that time, as its README's "initial calibration procedure" asks of
        a user (a 1 s still start with 3 s averaged: 1302 m ATE on 30 s of OS1-64; 1 s: 0.099 m).
        A start in motion keeps the shipped value (no still period to give)."""
        shipped = _get(params, self.CALIBRATION_TIME, 3.0)
        if 0.0 < setup.static_start_s < shipped:
            return {self.CALIBRATION_TIME: round(setup.static_start_s, 6)}
        return {}

    def launch_xml(self, params_file, setup):
        remaps = [("~pointcloud", setup.lidar_topic), ("~imu", setup.imu_topic),
                  ("~odom", "dlio/odom_node/odom"), ("~pose", "dlio/odom_node/pose"),
                  ("~path", "dlio/odom_node/path"), ("~kf_pose", "dlio/odom_node/keyframes"),
                  ("~kf_cloud", "dlio/odom_node/pointcloud/keyframe"),
                  ("~deskewed", "dlio/odom_node/pointcloud/deskewed")]
        return ("<launch>\n  <node ns=\"robot\" name=\"dlio_odom\" "
                "pkg=\"direct_lidar_inertial_odometry\" type=\"dlio_odom_node\" "
                "output=\"screen\" clear_params=\"true\">\n"
                "    <rosparam file=\"{}\" command=\"load\"/>\n{}  </node>\n</launch>\n").format(
                    params_file, "".join("    <remap from=\"{}\" to=\"{}\"/>\n".format(a, b)
                                         for a, b in remaps))


PEERS = [PointLio(), FastLio(), Dlio()]


def by_keys(keys):
    known = {p.key: p for p in PEERS}
    unknown = [k for k in keys if k not in known]
    if unknown:
        raise ValueError("unknown peer(s) {}; known: {}".format(", ".join(unknown),
                                                                ", ".join(known)))
    return [known[k] for k in keys]


# --- reading the shipped files from a built workspace ----------------------------------------

def _typed(value, kind):
    if kind == "bool":
        return value.strip().lower() in ("1", "true")
    if kind == "int":
        return int(value)
    if kind == "double":
        return float(value)
    if kind == "str":
        return value
    for conv in (int, float):
        try:
            return conv(value)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(value.lower(), value)


def launch_params(text):
    """The <param name type value> entries of a launch file (top level or inside its node, as
    both end up where the peer reads them), as {name: typed value}."""
    root = ET.fromstring(text)
    out = {}
    for el in root.iter("param"):
        if "value" in el.attrib and "name" in el.attrib:
            out[el.attrib["name"].lstrip("~")] = _typed(el.attrib["value"],
                                                       el.attrib.get("type", ""))
    return out


def find_package_source(ws, package):
    """Source folder of a catkin package under <ws>/src (symlinks followed), or None."""
    src = os.path.join(ws, "src")
    for dirpath, dirnames, filenames in os.walk(src, followlinks=True):
        if "package.xml" in filenames:
            try:
                root = ET.parse(os.path.join(dirpath, "package.xml")).getroot()
            except ET.ParseError:
                continue
            if (root.findtext("name") or "").strip() == package:
                return os.path.realpath(dirpath)
            dirnames[:] = []  # a package does not contain another
        if dirpath.count(os.sep) - src.count(os.sep) > 3:
            dirnames[:] = []
    return None


class Installed:
    """A peer found built in a workspace: executable, source folder, upstream commit."""

    def __init__(self, peer, ws):
        self.peer, self.ws = peer, ws
        self.source = find_package_source(ws, peer.package)
        exe = os.path.join(ws, "devel", "lib", peer.package, peer.executable)
        self.executable = exe if os.path.exists(exe) else None
        self.commit = None
        if self.source:
            r = subprocess.run(["git", "-C", self.source, "rev-parse", "HEAD"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            self.commit = r.stdout.strip() or None

    @property
    def found(self):
        return bool(self.source and self.executable)

    def why_not_found(self):
        if not self.source:
            return "not found: no package '{}' under {}/src".format(self.peer.package, self.ws)
        return "not found: {} not built ({}/devel/lib/{}/{} missing)".format(
            self.peer.package, self.ws, self.peer.package, self.peer.executable)

    def shipped(self, setup):
        """(shipped config dict, launch <param>s, file names) for this recording's sensor."""
        cfg_files, launch_file = self.peer.shipped_files(setup)
        if isinstance(cfg_files, str):
            cfg_files = (cfg_files,)
        config = {}
        for name in cfg_files:
            with open(os.path.join(self.source, name), "r", encoding="utf-8") as f:
                _merge(config, yaml.safe_load(f) or {})
        with open(os.path.join(self.source, launch_file), "r", encoding="utf-8") as f:
            lparams = launch_params(f.read())
        return config, lparams, list(cfg_files) + [launch_file]


def _merge(dst, src):
    for k, v in src.items():
        if isinstance(v, dict) and isinstance(dst.get(k), dict):
            _merge(dst[k], v)
        else:
            dst[k] = v
    return dst
