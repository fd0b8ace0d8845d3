"""What a user knows about a recording's sensors, read from its meta.yaml and pointwise_lio.yaml.

The peers' parameters are generated from this alone: topics, the LiDAR's message layout (the
driver it imitates), scan lines, the per-point time field and its unit, the IMU's accelerometer
unit and datasheet ranges, the NOMINAL extrinsic of the user-facing pointwise_lio.yaml, and how
long the recording starts at rest (the user held the sensor still; meta.yaml static_start).
Noise figures (true or nominal) are never read: a peer gets its own shipped defaults for them.
"""
import re
from dataclasses import dataclass, field

import yaml

G_STANDARD = 9.80665  # m/s^2 per g


class SensorError(Exception):
    pass


@dataclass
class SensorSetup:
    """A recording's sensors, frame-explicit (T_imu_lidar maps LiDAR points into the IMU frame).

    cloud_kind: ouster | velodyne | hesai | livox_pc2 | livox_custom (the driver it imitates;
    a cloud without a per-point time field, e.g. --cloud-fields xyz, keeps its family's kind and
    has time_field 'none', time_unit None: a user configures the peer for the same LiDAR).
    time_unit: s | ms | us | ns of the per-point time field; time_reference: "stamp" (time after
    the message stamp or the CustomMsg timebase) or "absolute".
    """
    lidar_model: str
    cloud_kind: str
    message_type: str
    lidar_topic: str
    imu_topic: str
    time_field: str
    time_unit: str
    time_reference: str
    rings: int
    scan_period_s: float
    min_range_m: float
    max_range_m: float
    imu_rate_hz: float
    accel_unit: str                     # "g" or "m/s^2"
    gyro_range_rad_s: float
    accel_range_m_s2: float
    p_imu_lidar: list = field(default_factory=lambda: [0.0, 0.0, 0.0])
    R_imu_lidar: list = field(default_factory=lambda: [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    duration_s: float = 0.0
    start_time_s: float = 0.0           # data time of the recording's first message
    lidar_time_offset_s: float = 0.0    # the nominal one of pointwise_lio.yaml (lidar/time_offset)
    static_start_s: float = 0.0         # how long the recording starts at rest (0: in motion)

    @property
    def accel_in_g(self):
        return self.accel_unit == "g"

    @property
    def livox_driver_package(self):
        """'livox_ros_driver' / 'livox_ros_driver2' for a CustomMsg, else None."""
        if self.cloud_kind != "livox_custom":
            return None
        return self.message_type.split("/")[0]


def time_unit_of(layout, time_field):
    """(unit, reference) of the per-point time field, from the layout's note after the field
    ('time float32 @18 (s after stamp)', 'timestamp float64 @18 (absolute ns)'); a CustomMsg's
    offset_time is ns after its timebase. (None, None) without a time field."""
    if time_field in ("none", "", None):
        return None, None
    if time_field == "offset_time":
        return "ns", "stamp"
    m = re.search(r"\b{}\s+\w+\s+@[\d/]+\s*\((absolute )?(s|ms|us|ns)\b".format(
        re.escape(time_field)), layout)
    if not m:
        raise SensorError("cloud/layout '{}': no unit note (e.g. '(ns after stamp)') after the "
                          "time field '{}'".format(layout, time_field))
    return m.group(2), ("absolute" if m.group(1) else "stamp")


def cloud_kind_of(lidar_model, message_type, time_field):
    if message_type.endswith("/CustomMsg"):
        return "livox_custom"
    for prefix, kind in (("ouster", "ouster"), ("velodyne", "velodyne"), ("hesai", "hesai"),
                         ("livox", "livox_pc2")):
        if lidar_model.startswith(prefix):
            return kind
    raise SensorError("meta.yaml lidar '{}': unknown LiDAR family (expected ouster_*, "
                      "velodyne_*, hesai_*, livox_*)".format(lidar_model))


def _need(d, path, where):
    cur = d
    for key in path.split("/"):
        if not isinstance(cur, dict) or key not in cur:
            raise SensorError("{}: missing '{}'".format(where, path))
        cur = cur[key]
    return cur


def _rows(flat, where):
    if len(flat) != 9:
        raise SensorError("{}: lidar/extrinsic_rotation needs 9 numbers (row-major), got {}"
                          .format(where, len(flat)))
    return [[float(x) for x in flat[i * 3:i * 3 + 3]] for i in range(3)]


def from_dicts(meta, odom, where="recording"):
    """SensorSetup from parsed meta.yaml and pointwise_lio.yaml (user-facing) dicts."""
    m, o = "{} meta.yaml".format(where), "{} pointwise_lio.yaml".format(where)
    cloud = _need(meta, "cloud", m)
    message_type = str(cloud.get("message_type", "sensor_msgs/PointCloud2"))
    time_field = str(cloud.get("time_field", "none"))
    layout = str(cloud.get("layout", ""))
    model = str(_need(meta, "lidar", m))
    unit, ref = time_unit_of(layout, time_field)
    lidar = _need(odom, "lidar", o)
    imu_o = _need(odom, "imu", o)
    return SensorSetup(
        lidar_model=model, cloud_kind=cloud_kind_of(model, message_type, time_field),
        message_type=message_type,
        lidar_topic=str(odom.get("lidar_topic") or _need(meta, "topics/lidar", m)),
        imu_topic=str(odom.get("imu_topic") or _need(meta, "topics/imu", m)),
        time_field=time_field, time_unit=unit, time_reference=ref,
        rings=int(_need(cloud, "rings", m)),
        scan_period_s=float(_need(cloud, "scan_period", m)),
        min_range_m=float(lidar.get("min_range", cloud.get("min_range", 0.0))),
        max_range_m=float(lidar.get("max_range", cloud.get("max_range", 100.0))),
        imu_rate_hz=float(_need(meta, "imu/rate", m)),
        accel_unit=str(imu_o.get("accel_unit", "m/s^2")),
        gyro_range_rad_s=float(_need(imu_o, "gyro_range", o)),
        accel_range_m_s2=float(_need(imu_o, "accel_range", o)),
        p_imu_lidar=[round(float(x), 9) for x in _need(lidar, "extrinsic_translation", o)],
        R_imu_lidar=_rows(_need(lidar, "extrinsic_rotation", o), o),
        duration_s=float(meta.get("duration", 0.0)),
        start_time_s=float(meta.get("start_time", 0.0)),
        lidar_time_offset_s=float(lidar.get("time_offset", 0.0)),
        static_start_s=0.0 if meta.get("moving_start") else float(meta.get("static_start", 0.0)))


def load(folder):
    """SensorSetup of a recording folder written by scripts/simulate."""
    def read(name):
        try:
            with open("{}/{}".format(folder, name), "r", encoding="utf-8") as f:
                return yaml.safe_load(f)
        except (OSError, yaml.YAMLError) as e:
            raise SensorError("cannot read {}/{}: {}".format(folder, name, e)) from e
    return from_dicts(read("meta.yaml"), read("pointwise_lio.yaml"), folder)
