"""Unit tests of the peers' parameter generation (peers.py, sensor.py): per peer and message
layout, the extrinsic conventions, the unit and range options; no peer needs to be installed.

  /usr/bin/python3 -m unittest discover -s scripts/pwlio_bench -p 'test_*.py'
"""
import copy
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from pwlio_bench import peer_runs, peers, sensor  # noqa: E402

LAYOUTS = {
    "velodyne": ("velodyne_vlp16", "sensor_msgs/PointCloud2", "time",
                 "velodyne_pointcloud XYZIRT: packed x y z intensity float32, ring uint16 @16, "
                 "time float32 @18 (s after stamp); point_step 22", 16),
    "ouster": ("ouster_os1_64", "sensor_msgs/PointCloud2", "t",
               "ouster_ros: organised, point_step 48: x y z float32 @0/4/8, intensity float32 "
               "@16, t uint32 @20 (ns after stamp), reflectivity uint16 @24, ring uint16 @26, "
               "ambient uint16 @28, range uint32 @32 (mm)", 64),
    "livox_custom": ("livox_avia", "livox_ros_driver/CustomMsg", "offset_time",
                     "Livox CustomMsg: timebase uint64 ns (first point), points with offset_time "
                     "uint32 ns, x y z float32, reflectivity tag line uint8", 6),
    "livox_pc2": ("livox_mid360", "sensor_msgs/PointCloud2", "timestamp",
                  "livox_ros_driver2 PointCloud2: packed x y z intensity float32, tag uint8 @16, "
                  "line uint8 @17, timestamp float64 @18 (absolute ns); point_step 26", 4),
    "hesai": ("hesai_xt32", "sensor_msgs/PointCloud2", "timestamp",
              "HesaiLidar_General_ROS: x y z float32 @0/4/8, intensity float32 @16, timestamp "
              "float64 @24 (absolute s), ring uint16 @32; point_step 48", 32),
}

# A rotation that is not its own transpose, so a transposed convention is caught.
R_TEST = [0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0]
T_TEST = [0.1, -0.2, 0.3]


def recording(kind, accel_in_g=False, time_offset=0.0):
    model, msg, field, layout, rings = LAYOUTS[kind]
    meta = {"lidar": model, "duration": 30.0,
            "topics": {"lidar": "/meta/lidar", "imu": "/meta/imu"},
            "cloud": {"message_type": msg, "layout": layout, "time_field": field, "rings": rings,
                      "scan_period": 0.1, "min_range": 0.5, "max_range": 100.0},
            "imu": {"rate": 400.0, "gyro_noise": 123.0, "accel_noise": 456.0},
            "T_imu_lidar": {"translation": [9, 9, 9], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1]},
            "moving_start": False, "static_start": 1.5}
    odom = {"imu_topic": "/my/imu", "lidar_topic": "/my/points",
            "imu": {"accel_unit": "g" if accel_in_g else "m/s^2", "gyro_range": 34.9,
                    "accel_range": 78.4532, "gyro_noise": 123.0, "accel_noise": 456.0,
                    "gyro_bias_walk": 789.0, "accel_bias_walk": 321.0},
            "lidar": {"extrinsic_translation": T_TEST, "extrinsic_rotation": R_TEST,
                      "time_offset": time_offset, "min_range": 0.5, "max_range": 100.0}}
    return sensor.from_dicts(meta, odom)


SHIPPED_HKU = {"common": {"lid_topic": "/livox/lidar", "imu_topic": "/livox/imu"},
               "preprocess": {"lidar_type": 1, "scan_line": 6, "timestamp_unit": 1, "blind": 4},
               "mapping": {"acc_cov": 0.1, "gyr_cov": 0.1, "b_acc_cov": 0.0001,
                           "imu_meas_acc_cov": 0.1, "acc_norm": 1.0, "satu_acc": 3.0,
                           "satu_gyro": 35, "extrinsic_est_en": True,
                           "extrinsic_T": [0.04165, 0.02326, -0.0284],
                           "extrinsic_R": [1, 0, 0, 0, 1, 0, 0, 0, 1]},
               "pcd_save": {"pcd_save_en": True}}
SHIPPED_DLIO = {"dlio": {"odom": {"gravity": 9.80665, "gicp": {"maxIterations": 32}},
                         "extrinsics": {"baselink2imu": {"t": [0.006, -0.011, 0.007],
                                                         "R": [1, 0, 0, 0, 1, 0, 0, 0, 1]},
                                        "baselink2lidar": {"t": [0, 0, 0],
                                                           "R": [1, 0, 0, 0, 1, 0, 0, 0, 1]}}}}


def all_values(d):
    if isinstance(d, dict):
        for v in d.values():
            yield from all_values(v)
    elif isinstance(d, list):
        for v in d:
            yield from all_values(v)
    else:
        yield d


class SensorSetupTest(unittest.TestCase):
    def test_layouts(self):
        expect = {"velodyne": ("s", "stamp"), "ouster": ("ns", "stamp"),
                  "livox_custom": ("ns", "stamp"), "livox_pc2": ("ns", "absolute"),
                  "hesai": ("s", "absolute")}
        for kind, (unit, ref) in expect.items():
            s = recording(kind)
            self.assertEqual(s.cloud_kind, kind)
            self.assertEqual((s.time_unit, s.time_reference), (unit, ref), kind)

    def test_user_facing_files_win(self):
        s = recording("velodyne")
        self.assertEqual((s.lidar_topic, s.imu_topic), ("/my/points", "/my/imu"))
        self.assertEqual(s.p_imu_lidar, T_TEST)  # the nominal one, not meta's true [9, 9, 9]
        self.assertEqual(s.imu_rate_hz, 400.0)
        self.assertEqual(s.static_start_s, 1.5)

    def test_no_time_field_keeps_the_family(self):
        model, msg, _, layout, rings = LAYOUTS["velodyne"]
        self.assertEqual(sensor.cloud_kind_of(model, msg, "none"), "velodyne")
        self.assertEqual(sensor.time_unit_of("XYZIR", "none"), (None, None))
        s = recording("velodyne")
        s.time_field, s.time_unit = "none", None
        p, changes = peers.FastLio().params(s, copy.deepcopy(SHIPPED_HKU), {})
        self.assertEqual(p["preprocess"]["lidar_type"], 2)
        self.assertEqual(p["preprocess"]["timestamp_unit"], 1)  # shipped, as nothing is known
        self.assertNotIn("preprocess/timestamp_unit", changes)

    def test_moving_start_has_no_still_period(self):
        model, msg, field, layout, rings = LAYOUTS["ouster"]
        s = recording("ouster")
        meta = {"lidar": model, "topics": {"lidar": "/l", "imu": "/i"}, "imu": {"rate": 200.0},
                "cloud": {"message_type": msg, "layout": layout, "time_field": field,
                          "rings": rings, "scan_period": 0.1},
                "moving_start": True, "static_start": 1.0}
        odom = {"imu": {"gyro_range": 35.0, "accel_range": 78.0},
                "lidar": {"extrinsic_translation": T_TEST, "extrinsic_rotation": R_TEST}}
        self.assertEqual(sensor.from_dicts(meta, odom).static_start_s, 0.0)
        self.assertEqual(s.static_start_s, 1.5)

    def test_bad_input_names_the_field(self):
        with self.assertRaisesRegex(sensor.SensorError, "time field 'stamp_x'"):
            sensor.time_unit_of("x y z float32", "stamp_x")
        with self.assertRaisesRegex(sensor.SensorError, "unknown LiDAR family"):
            sensor.cloud_kind_of("sick_tim", "sensor_msgs/PointCloud2", "time")

    def test_load_from_folder(self):
        import yaml
        s0 = recording("ouster")
        with tempfile.TemporaryDirectory() as d:
            meta = {"lidar": "ouster_os1_64", "duration": 12.0, "topics": {"lidar": "/a",
                                                                            "imu": "/b"},
                    "cloud": {"message_type": "sensor_msgs/PointCloud2",
                              "layout": LAYOUTS["ouster"][3], "time_field": "t", "rings": 64,
                              "scan_period": 0.1}, "imu": {"rate": 100.0}}
            odom = {"imu": {"accel_unit": "m/s^2", "gyro_range": 1.0, "accel_range": 2.0},
                    "lidar": {"extrinsic_translation": [0, 0, 0],
                              "extrinsic_rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1]}}
            for name, data in (("meta.yaml", meta), ("pointwise_lio.yaml", odom)):
                with open(os.path.join(d, name), "w") as f:
                    yaml.safe_dump(data, f)
            s = sensor.load(d)
        self.assertEqual((s.lidar_topic, s.imu_topic, s.rings), ("/a", "/b", 64))
        self.assertEqual(s.cloud_kind, s0.cloud_kind)


class ExtrinsicTest(unittest.TestCase):
    def test_hku_and_dlio_map_lidar_points_into_the_imu_frame(self):
        s = recording("ouster")
        p_lidar = np.array([1.0, 2.0, 3.0])
        R = np.array(R_TEST).reshape(3, 3)
        expected = R @ p_lidar + np.array(T_TEST)
        t, r = peers.hku_extrinsic(s)
        np.testing.assert_allclose(np.array(r).reshape(3, 3) @ p_lidar + t, expected)
        ext = peers.dlio_extrinsic(s)
        b2l, b2i = ext["baselink2lidar"], ext["baselink2imu"]
        np.testing.assert_allclose(np.array(b2l["R"]).reshape(3, 3) @ p_lidar + b2l["t"],
                                   expected)
        np.testing.assert_allclose(np.array(b2i["R"]).reshape(3, 3), np.eye(3))
        np.testing.assert_allclose(b2i["t"], 0.0)


class FastLioParamsTest(unittest.TestCase):
    def params(self, kind, **kw):
        s = recording(kind, **kw)
        return peers.FastLio().params(s, copy.deepcopy(SHIPPED_HKU), {"point_filter_num": 3})

    def test_per_layout(self):
        for kind, (ltype, unit) in {"velodyne": (2, 0), "ouster": (3, 3),
                                    "livox_custom": (1, None)}.items():
            p, _ = self.params(kind)
            self.assertEqual(p["preprocess"]["lidar_type"], ltype, kind)
            self.assertEqual(p["preprocess"]["scan_line"], LAYOUTS[kind][4])
            self.assertEqual(p["preprocess"]["scan_rate"], 10)
            if unit is not None:
                self.assertEqual(p["preprocess"]["timestamp_unit"], unit, kind)
            self.assertEqual(p["common"], {"lid_topic": "/my/points", "imu_topic": "/my/imu",
                                           "time_offset_lidar_to_imu": 0.0})

    def test_user_values_replace_shipped_ones_and_noise_stays_shipped(self):
        p, changes = self.params("velodyne")
        self.assertEqual(p["mapping"]["extrinsic_T"], T_TEST)
        self.assertEqual(p["mapping"]["extrinsic_R"], R_TEST)
        self.assertFalse(p["mapping"]["extrinsic_est_en"])
        self.assertEqual(p["point_filter_num"], 3)           # the shipped launch file's
        self.assertEqual(p["preprocess"]["blind"], 4)        # shipped tuning kept
        self.assertEqual(p["mapping"]["acc_cov"], 0.1)       # shipped noise kept
        self.assertFalse(p["pcd_save"]["pcd_save_en"])
        for noise in (123.0, 456.0, 789.0, 321.0):           # the recording's noise, never
            self.assertNotIn(noise, list(all_values(p)))
        self.assertIn("mapping/extrinsic_T", changes)
        self.assertNotIn("mapping/acc_cov", changes)

    def test_time_offset_sign(self):
        # pointwise_lio's lidar/time_offset is added to LiDAR times; FAST-LIO subtracts its own.
        p, _ = self.params("velodyne", time_offset=0.01)
        self.assertAlmostEqual(p["common"]["time_offset_lidar_to_imu"], -0.01)

    def test_unsupported_layouts(self):
        for kind in ("livox_pc2", "hesai"):
            with self.assertRaises(peers.Unsupported):
                peers.FastLio().shipped_files(recording(kind))

    def test_shipped_files_per_model(self):
        self.assertEqual(peers.FastLio().shipped_files(recording("livox_custom"))[0],
                         "config/avia.yaml")
        s = recording("livox_custom")
        s.lidar_model = "livox_mid360"
        self.assertEqual(peers.FastLio().shipped_files(s)[0], "config/mid360.yaml")
        self.assertEqual(peers.FastLio().shipped_files(recording("ouster"))[0],
                         "config/ouster64.yaml")


class PointLioParamsTest(unittest.TestCase):
    def test_accel_unit_and_ranges(self):
        for in_g, norm, satu in ((True, 1.0, 8.0), (False, 9.81, 78.4532)):
            s = recording("livox_custom", accel_in_g=in_g)
            p, _ = peers.PointLio().params(s, copy.deepcopy(SHIPPED_HKU), {})
            self.assertEqual(p["mapping"]["acc_norm"], norm)
            self.assertAlmostEqual(p["mapping"]["satu_acc"], satu, places=3)
            self.assertEqual(p["mapping"]["satu_gyro"], 34.9)
            self.assertAlmostEqual(p["mapping"]["imu_time_inte"], 0.0025)
            self.assertEqual(p["mapping"]["imu_meas_acc_cov"], 0.1)  # shipped noise

    def test_hesai_is_its_type_4(self):
        s = recording("hesai")
        p, _ = peers.PointLio().params(s, copy.deepcopy(SHIPPED_HKU), {})
        self.assertEqual((p["preprocess"]["lidar_type"], p["preprocess"]["timestamp_unit"]),
                         (4, 0))


class DlioParamsTest(unittest.TestCase):
    def test_pointcloud2_layouts(self):
        for kind in ("velodyne", "ouster", "livox_pc2", "hesai"):
            s = recording(kind)
            p, changes = peers.Dlio().params(s, copy.deepcopy(SHIPPED_DLIO), {})
            ext = p["dlio"]["extrinsics"]
            self.assertEqual(ext["baselink2lidar"]["t"], T_TEST)
            self.assertEqual(ext["baselink2imu"]["t"], [0.0, 0.0, 0.0])
            self.assertEqual(p["dlio"]["odom"]["gicp"]["maxIterations"], 32)
            self.assertNotIn("dlio/odom/gravity", changes)

    def test_unsupported(self):
        with self.assertRaisesRegex(peers.Unsupported, "PointCloud2"):
            peers.Dlio().shipped_files(recording("livox_custom"))
        with self.assertRaisesRegex(peers.Unsupported, "m/s\\^2"):
            peers.Dlio().shipped_files(recording("ouster", accel_in_g=True))

    def test_calibration_time_is_the_still_start(self):
        shipped = copy.deepcopy(SHIPPED_DLIO)
        shipped["dlio"]["odom"]["imu"] = {"calibration": {"time": 3}}
        s = recording("ouster")
        for still, expect in ((1.0, 1.0), (0.0, 3), (5.0, 3)):
            s.static_start_s = still
            p, changes = peers.Dlio().params(s, copy.deepcopy(shipped), {})
            self.assertEqual(p["dlio"]["odom"]["imu"]["calibration"]["time"], expect, still)
            self.assertEqual(peers.Dlio.CALIBRATION_TIME in changes, expect != 3, still)

    def test_launch_remaps_topics(self):
        xml = peers.Dlio().launch_xml("/tmp/p.yaml", recording("ouster"))
        self.assertIn('<remap from="~pointcloud" to="/my/points"/>', xml)
        self.assertIn('<remap from="~odom" to="dlio/odom_node/odom"/>', xml)


class LaunchParamsTest(unittest.TestCase):
    def test_typed_params_top_level_and_in_node(self):
        text = """<launch><arg name="rviz" default="true" />
          <param name="feature_extract_enable" type="bool" value="0"/>
          <node pkg="p" type="t" name="n"><param name="filter_size_map" type="double"
            value="0.4" /><param name="point_filter_num" type="int" value="4"/></node>
          launch-prefix="gdb -ex run --args"</launch>"""
        self.assertEqual(peers.launch_params(text), {"feature_extract_enable": False,
                                                     "filter_size_map": 0.4,
                                                     "point_filter_num": 4})

    def test_not_found_in_an_empty_workspace(self):
        with tempfile.TemporaryDirectory() as ws:
            os.makedirs(os.path.join(ws, "src"))
            inst = peers.Installed(peers.FastLio(), ws)
            self.assertFalse(inst.found)
            self.assertIn("not found", inst.why_not_found())

    def test_by_keys(self):
        self.assertEqual([p.name for p in peers.by_keys(["dlio", "point_lio"])],
                         ["DLIO", "Point-LIO"])
        with self.assertRaisesRegex(ValueError, "unknown peer"):
            peers.by_keys(["loam"])


class OursLiveParamsTest(unittest.TestCase):
    def test_set_overrides_go_into_a_copy_of_the_recordings_yaml(self):
        import yaml
        with tempfile.TemporaryDirectory() as rec, tempfile.TemporaryDirectory() as out:
            with open(os.path.join(rec, "pointwise_lio.yaml"), "w") as f:
                yaml.safe_dump({"imu": {"accel_unit": "g", "saturation_check": True}}, f)
            same = peer_runs.extra_params(rec, [], out)
            self.assertEqual(same, os.path.join(rec, "pointwise_lio.yaml"))
            path = peer_runs.extra_params(rec, ["imu/saturation_check=false",
                                                "backend/enable=true"], out)
            with open(path) as f:
                p = yaml.safe_load(f)
            self.assertEqual(p, {"imu": {"accel_unit": "g", "saturation_check": False},
                                 "backend": {"enable": True}})


class _FakeInstalled:
    """peers.Installed without a workspace: FAST-LIO2 with SHIPPED_HKU."""
    peer, commit = peers.FastLio(), "0" * 40

    def shipped(self, setup):
        return copy.deepcopy(SHIPPED_HKU), {"point_filter_num": 4}, ["config/velodyne.yaml"]


class PeerSetTest(unittest.TestCase):
    def test_override_replaces_the_generated_value_and_is_listed(self):
        import yaml
        with tempfile.TemporaryDirectory() as out:
            _, changes, _ = peer_runs.generate(_FakeInstalled(), recording("velodyne"), out,
                                               {"point_filter_num": 3, "preprocess/blind": 1.0})
            with open(os.path.join(out, "params.yaml")) as f:
                p = yaml.safe_load(f)
        self.assertEqual((p["point_filter_num"], p["preprocess"]["blind"]), (3, 1.0))
        self.assertEqual(changes["point_filter_num (--peer-set)"], 3)

    def test_cli_parses_peer_key_value(self):
        from pwlio_bench import cli
        self.assertEqual(cli.parse_overrides(["point_lio:point_filter_num=3",
                                              "point_lio:preprocess/blind=1.0",
                                              "dlio:dlio/odom/imu/calibration/time=1"]),
                         {"point_lio": {"point_filter_num": 3, "preprocess/blind": 1.0},
                          "dlio": {"dlio/odom/imu/calibration/time": 1}})
        for bad in ("point_filter_num=3", "point_lio:=3", "loam:a=1"):
            with self.assertRaises(ValueError, msg=bad):
                cli.parse_overrides([bad])


if __name__ == "__main__":
    unittest.main()
