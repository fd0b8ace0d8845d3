"""What the peers section says about how each peer reads the simulated recordings: findings of
experiments on the harness's own peer runs (peer_runs.generate + live.run_live, as
`scripts/benchmark --peer-set` makes them), with the recording and the parameters that were
changed. Text only; docs/BENCHMARK.md gets it through PeerBench.section.
"""

OUSTER_RECORDING = ("`scripts/simulate --columns 512 --duration 30 --lidar ouster_os1_64 "
                    "--scene campus --seed 1 --trajectory handheld` (realistic defaults)")

# (variant, Point-LIO ATE m, FAST-LIO2 ATE m), live at 1x on OUSTER_RECORDING (2026-12-18).
OUSTER_VARIANTS = (
    ("as generated: `point_filter_num` 4, `blind` 4 m (both shipped)", "0.123", "0.144"),
    ("`--peer-set` `point_filter_num=3` (512 = 2 mod 3: each beam keeps other columns)",
     "0.012", "0.017"),
    ("`point_filter_num=5` (512 = 2 mod 5; fewer points than 4)", "0.011", "0.015"),
    ("`point_filter_num` 4 on a copy with beam r's row rolled by r mod 4 columns "
     "(`pwlio_bench/ouster_stagger.py`: what 4 keeps of a real, staggered OS1-64)",
     "0.021", "0.016"),
    ("`preprocess/blind=1.0` (shipped 4 m)", "0.136", "0.148"),
    ("`--columns 1024` (4 keeps 256 columns, 1.4 deg apart)", "0.021", "0.016"),
    ("`--extrinsic 0,0,0,0,0,0,1` (no 180 deg between the Ouster's IMU and LiDAR)",
     "0.138", "0.103"),
)


def ouster_note():
    """Markdown lines: why Point-LIO and FAST-LIO2 drift on the simulated OS1-64."""
    rows = ["| variant | Point-LIO | FAST-LIO2 |", "|---|---|---|"]
    rows += ["| {} | {} | {} |".format(*v) for v in OUSTER_VARIANTS]
    return [
        "**Ouster OS1-64: why Point-LIO and FAST-LIO2 drift.** Their shipped "
        "`mapping_ouster64.launch` keeps every 4th point of a cloud (`point_filter_num: 4`: "
        "point i is kept when i % 4 == 0). An ouster_ros cloud is organised row-major (one row "
        "per beam, 512/1024/2048 columns), so this keeps the same whole columns (0, 4, 8, ...) "
        "of every beam, in every scan. The simulated OS1 has no beam azimuth offsets, so each "
        "kept column is a straight line, vertical on a wall and radial on the ground. A real "
        "OS1-64 fires its beams in 4 staggered sets (`beam_azimuth_angles` of its metadata, "
        "about +3.1, +0.9, -1.2, -3.4 deg repeating on the first generation), so the same "
        "columns give it staggered points; an Ouster whose beams are aligned (some OS1-32 "
        "variants: all within 0.2 deg) gives straight columns like the simulator. Both peers fit a plane to the 5 map "
        "points nearest each scan point (least squares, accepted when all 5 lie within 0.1 m "
        "of it): 5 points on one line fit every plane through that line, so the residual "
        "pulls along a direction that is not the surface's normal, towards the ray that hit "
        "there before. The map of the still start is made of exactly these rays, so once the "
        "sensor moves the update holds it back at the start pose: in the first 1.4 s of "
        "motion FAST-LIO2 followed 0.15 m of the 0.53 m walked and none of the 3.7 deg of "
        "yaw; the 3.6 deg of yaw it missed stay in its estimate and turn into sideways drift "
        "(the ATE below). The variants, each changing one thing, on " + OUSTER_RECORDING +
        " (ATE RMSE m, live at 1x):",
        "", *rows, "",
        "Ruled out as well: the per-point time `t` is uint32 ns after the header stamp = the "
        "scan start, as ouster_ros writes it and both read it (`timestamp_unit: 3`, shipped; "
        "`scan_rate` 10 Hz); `ring` is uint16 in ouster_ros 0.10+ and in the simulator but "
        "uint8 in both peers' point type, so PCL's `fromROSMsg` warns \"Failed to find match "
        "for field 'ring'\" on every scan and leaves it 0, which changes nothing: their Ouster "
        "path reads `ring` only for feature extraction, which the shipped launch turns off "
        "(FAST-LIO2 `feature_extract_enable: 0`; Point-LIO has none for Ouster). The harness "
        "keeps `point_filter_num: 4`: it is what each README and shipped launch file gives an "
        "OS1-64 user, and on a real OS1-64 it keeps staggered points (the rolled copy). So on "
        "the Ouster runs the two peers are measured on a beam pattern a real OS1-64 does not "
        "have, and those ATE ratios are no fair comparison with them until the simulator "
        "models the OS1-64's beam azimuth offsets (each beam's azimuth offset, its firing "
        "time the column's).", ""]


def dlio_note():
    """Markdown lines: DLIO's IMU calibration time and the still start."""
    return [
        "**DLIO's IMU calibration.** DLIO averages its first `dlio/odom/imu/calibration/time` "
        "(shipped 3 s) of IMU data as if the sensor were at rest (gyro bias, accel bias, "
        "gravity direction). The recordings start still for 1 s (meta.yaml `static_start`), "
        "so the harness gives it that time, as its README's \"initial calibration procedure\" "
        "asks of a user; with the shipped 3 s the ramp to walking speed is taken for biases: "
        "on " + OUSTER_RECORDING + " ATE 1302 m (lost track) with 3 s, 0.099 m with 1 s; on "
        "the 30 s legged VLP-16 warehouse recording 0.082 m with 3 s, 0.024 m with 1 s.", ""]


def notes():
    return ouster_note() + dlio_note()
