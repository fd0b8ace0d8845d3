# Bag regression baseline: what each case of test/regression/bag_cases.yaml is held to
# (test_regression_bag_suite_test, docs/REGRESSION.md). Written by `scripts/test --update-baseline`
# (scripts/regression_baseline.py); a change of it is a reviewed commit that gives its reason.
# simulated.<case>: mean over the seeds of each figure; upper: fails above measured + margin,
# lower: fails below measured - margin; margin = clamp(3 sigma / sqrt(n), floor, cap) x measured
# with floor/cap 10/25 % (ATE), 10/100 % (end drift, rotation), 2/10 % (points fused, poses);
# exact: per seed, must be equal. real.<clip>: exact counts and the point-time decision.
simulated:
  aggressive_avia_custom_msg:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0292762, margin: 0.00292762, sigma: 0.000644288, per_seed: [0.0286098, 0.0293284, 0.0289621, 0.0291556, 0.0303252]}
      end_drift_m: {measured: 0.0939961, margin: 0.0939961, sigma: 0.0759792, per_seed: [0.0392923, 0.211799, 0.0441739, 0.130083, 0.0446323]}
      rotation_deg: {measured: 0.493025, margin: 0.0493025, sigma: 0.0338912, per_seed: [0.499338, 0.471941, 0.509343, 0.44842, 0.536085]}
    lower:
      points_fused: {measured: 829073, margin: 16581.5, sigma: 1694.9, per_seed: [828561, 831099, 828635, 830316, 826752]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5981092, 5980560, 5980775, 5980489, 5980379]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [549, 549, 549, 549, 549]
      saturated_accel: [102, 103, 103, 103, 102]
  corridor_vlp16_xyzirt:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0121503, margin: 0.00303756, sigma: 0.00500202, per_seed: [0.00953625, 0.0155874, 0.0119469, 0.0182122, 0.00546853]}
      end_drift_m: {measured: 0.162163, margin: 0.0927085, sigma: 0.0691008, per_seed: [0.234415, 0.196795, 0.0803858, 0.202888, 0.0963308]}
      rotation_deg: {measured: 0.417854, margin: 0.417854, sigma: 0.329776, per_seed: [0.721154, 0.0820374, 0.781895, 0.398317, 0.105867]}
    lower:
      points_fused: {measured: 306444, margin: 6128.88, sigma: 658.579, per_seed: [307267, 305550, 306655, 306694, 306055]}
      poses: {measured: 7901, margin: 158.02, sigma: 0, per_seed: [7901, 7901, 7901, 7901, 7901]}
    exact:
      scans: [400, 400, 400, 400, 400]
      scans_refused: [0, 0, 0, 0, 0]
      points: [11454332, 11453613, 11453947, 11453631, 11453068]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  drone_avia_pointcloud2:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0199721, margin: 0.00499302, sigma: 0.00628007, per_seed: [0.0157662, 0.0304234, 0.0159485, 0.0213289, 0.0163933]}
      end_drift_m: {measured: 0.229055, margin: 0.229055, sigma: 0.235352, per_seed: [0.0176913, 0.0731601, 0.0884494, 0.526861, 0.439115]}
      rotation_deg: {measured: 0.0435131, margin: 0.0161676, sigma: 0.0120506, per_seed: [0.0315677, 0.0572587, 0.0316773, 0.0539526, 0.0431093]}
    lower:
      points_fused: {measured: 1.06486e+06, margin: 21297.2, sigma: 6768.8, per_seed: [1069074, 1069321, 1053309, 1068304, 1064293]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5397304, 5396697, 5396878, 5396692, 5396664]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  handheld_mid360_custom_msg:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00381651, margin: 0.000954126, sigma: 0.000981418, per_seed: [0.00307825, 0.00553284, 0.00334913, 0.00348037, 0.00364194]}
      end_drift_m: {measured: 0.0677991, margin: 0.0677991, sigma: 0.0552827, per_seed: [0.00961231, 0.0660019, 0.0226393, 0.145558, 0.0951835]}
      rotation_deg: {measured: 0.074291, margin: 0.0125474, sigma: 0.00935228, per_seed: [0.0704005, 0.0630292, 0.0740459, 0.0753075, 0.0886717]}
    lower:
      points_fused: {measured: 937009, margin: 18740.2, sigma: 2324.65, per_seed: [934793, 939462, 935501, 939595, 935695]}
      poses: {measured: 5889.6, margin: 117.792, sigma: 4.09878, per_seed: [5886, 5891, 5891, 5895, 5885]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5900510, 5899999, 5900182, 5899908, 5899843]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  handheld_os1_64:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00186102, margin: 0.000333371, sigma: 0.00024848, per_seed: [0.00170519, 0.00192295, 0.00154266, 0.00219466, 0.00193964]}
      end_drift_m: {measured: 0.0533227, margin: 0.0533227, sigma: 0.0535938, per_seed: [0.00832878, 0.140521, 0.01126, 0.0600289, 0.0464747]}
      rotation_deg: {measured: 0.148128, margin: 0.0920115, sigma: 0.0685813, per_seed: [0.141433, 0.178699, 0.0846449, 0.248615, 0.087248]}
    lower:
      points_fused: {measured: 645435, margin: 12908.7, sigma: 375.257, per_seed: [645144, 645037, 645356, 645719, 645918]}
      poses: {measured: 3900.4, margin: 78.008, sigma: 0.547723, per_seed: [3900, 3900, 3900, 3901, 3901]}
    exact:
      scans: [200, 200, 200, 200, 200]
      scans_refused: [0, 0, 0, 0, 0]
      points: [6106907, 6106407, 6106575, 6106270, 6106166]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  legged_vlp16_xyzir:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0144656, margin: 0.00224345, sigma: 0.00167217, per_seed: [0.0166387, 0.0121958, 0.0136639, 0.0145514, 0.0152781]}
      end_drift_m: {measured: 0.187941, margin: 0.180745, sigma: 0.134719, per_seed: [0.0776949, 0.0195596, 0.234022, 0.342474, 0.265956]}
      rotation_deg: {measured: 0.119215, margin: 0.0341436, sigma: 0.0254491, per_seed: [0.150025, 0.141593, 0.0996199, 0.112227, 0.0926104]}
    lower:
      points_fused: {measured: 689152, margin: 13783, sigma: 1225.81, per_seed: [688484, 687320, 690091, 690166, 689698]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [8592275, 8591473, 8591874, 8591722, 8591318]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
real:
  real_os0_128_1scan:
    exact: {scans: 1, scans_refused: 0, points: 96909, imu_samples: 10, imu_refused: 0}
    point_times: "PointCloud2 [x:float32@0 y:float32@4 z:float32@8 intensity:float32@12 t:uint32@16 reflectivity:uint16@20 ring:uint16@22 range:uint32@24]: per-point time from field 't' (uint32, ns, relative, configured)"
  real_os0_32_1scan:
    exact: {scans: 1, scans_refused: 0, points: 21631, imu_samples: 10, imu_refused: 0}
    point_times: "PointCloud2 [x:float32@0 y:float32@4 z:float32@8 intensity:float32@12 t:uint32@16 reflectivity:uint16@20 ring:uint16@22 range:uint32@24]: per-point time from field 't' (uint32, ns, relative, configured)"
  real_os1_128_3scans:
    exact: {scans: 3, scans_refused: 0, points: 322484, imu_samples: 30, imu_refused: 0}
    point_times: "PointCloud2 [x:float32@0 y:float32@4 z:float32@8 intensity:float32@12 t:uint32@16 reflectivity:uint16@20 ring:uint16@22 range:uint32@24]: per-point time from field 't' (uint32, ns, relative, configured)"
  real_os1_64_driver_2scans:
    exact: {scans: 2, scans_refused: 0, points: 91525, imu_samples: 17, imu_refused: 0}
    point_times: "PointCloud2 [x:float32@0 y:float32@4 z:float32@8 intensity:float32@16 t:uint32@20 reflectivity:uint16@24 ring:uint8@26 noise:uint16@28 range:uint32@32]: per-point time from field 't' (uint32, ns, relative, configured)"
  real_os2_128_1scan:
    exact: {scans: 1, scans_refused: 0, points: 119594, imu_samples: 10, imu_refused: 0}
    point_times: "PointCloud2 [x:float32@0 y:float32@4 z:float32@8 intensity:float32@12 t:uint32@16 reflectivity:uint16@20 ring:uint16@22 range:uint32@24]: per-point time from field 't' (uint32, ns, relative, configured)"
