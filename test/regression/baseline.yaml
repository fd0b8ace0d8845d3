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
      ate_m: {measured: 0.0624654, margin: 0.00899061, sigma: 0.0067012, per_seed: [0.0643154, 0.0575943, 0.0732477, 0.0603309, 0.0568385]}
      end_drift_m: {measured: 0.423832, margin: 0.167591, sigma: 0.124915, per_seed: [0.402929, 0.557299, 0.393291, 0.524009, 0.241633]}
      rotation_deg: {measured: 3.00124, margin: 0.300124, sigma: 0.104684, per_seed: [2.9874, 2.83637, 2.9993, 3.08322, 3.09991]}
    lower:
      points_fused: {measured: 781227, margin: 35480.2, sigma: 26445.4, per_seed: [823860, 781221, 782764, 758059, 760233]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5981246, 5981169, 5980168, 5980104, 5977670]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [573, 573, 573, 573, 574]
      saturated_accel: [114, 116, 110, 115, 114]
  corridor_vlp16_xyzirt:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0240018, margin: 0.00600045, sigma: 0.0141788, per_seed: [0.0169198, 0.0462276, 0.0142865, 0.0299734, 0.0126016]}
      end_drift_m: {measured: 0.330697, margin: 0.142562, sigma: 0.106259, per_seed: [0.357939, 0.493597, 0.235058, 0.237221, 0.329669]}
      rotation_deg: {measured: 1.34096, margin: 1.19983, sigma: 0.894301, per_seed: [1.31574, 1.1839, 0.388184, 1.00799, 2.809]}
    lower:
      points_fused: {measured: 194497, margin: 19449.7, sigma: 16782.5, per_seed: [210359, 210303, 182301, 172785, 196737]}
      poses: {measured: 7901, margin: 158.02, sigma: 0, per_seed: [7901, 7901, 7901, 7901, 7901]}
    exact:
      scans: [400, 400, 400, 400, 400]
      scans_refused: [0, 0, 0, 0, 0]
      points: [11454299, 11453789, 11453888, 11453587, 11453036]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  drone_avia_pointcloud2:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.0768985, margin: 0.0192246, sigma: 0.0164868, per_seed: [0.0617826, 0.0890795, 0.0563418, 0.0862066, 0.091082]}
      end_drift_m: {measured: 0.985513, margin: 0.313116, sigma: 0.233383, per_seed: [0.80833, 0.816594, 1.03988, 1.36848, 0.89428]}
      rotation_deg: {measured: 0.493049, margin: 0.0493049, sigma: 0.0280197, per_seed: [0.507074, 0.459921, 0.469304, 0.527972, 0.500973]}
    lower:
      points_fused: {measured: 971421, margin: 32767.4, sigma: 24423.4, per_seed: [1008821, 947516, 954077, 980679, 966011]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5399041, 5399264, 5396476, 5397505, 5394085]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  handheld_mid360_custom_msg:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00951634, margin: 0.00237908, sigma: 0.00331952, per_seed: [0.00606545, 0.0137602, 0.00970594, 0.0116364, 0.00641363]}
      end_drift_m: {measured: 0.256126, margin: 0.102123, sigma: 0.076118, per_seed: [0.178495, 0.262299, 0.198719, 0.373058, 0.268058]}
      rotation_deg: {measured: 0.493277, margin: 0.0493277, sigma: 0.0242548, per_seed: [0.516529, 0.471866, 0.521141, 0.470163, 0.486686]}
    lower:
      points_fused: {measured: 929580, margin: 18591.6, sigma: 5755.36, per_seed: [921771, 934097, 926656, 936097, 929277]}
      poses: {measured: 5889.6, margin: 117.792, sigma: 4.09878, per_seed: [5886, 5891, 5891, 5895, 5885]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [5901735, 5902503, 5900957, 5901309, 5901922]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  handheld_os1_64:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00927793, margin: 0.00231948, sigma: 0.00343694, per_seed: [0.0116619, 0.0132803, 0.00973174, 0.00684497, 0.00487078]}
      end_drift_m: {measured: 0.163652, margin: 0.0420269, sigma: 0.031325, per_seed: [0.182324, 0.17166, 0.13062, 0.13218, 0.201476]}
      rotation_deg: {measured: 0.707442, margin: 0.319915, sigma: 0.23845, per_seed: [0.853608, 0.518945, 0.75814, 0.413487, 0.993028]}
    lower:
      points_fused: {measured: 583542, margin: 11670.8, sigma: 1851.57, per_seed: [586708, 582911, 583571, 582282, 582237]}
      poses: {measured: 3900.4, margin: 78.008, sigma: 0.547723, per_seed: [3900, 3900, 3900, 3901, 3901]}
    exact:
      scans: [200, 200, 200, 200, 200]
      scans_refused: [0, 0, 0, 0, 0]
      points: [6104866, 6104416, 6104441, 6104008, 6104050]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  legged_stand_then_trot_100hz:
    seeds: [1, 2, 3]
    upper:
      ate_m: {measured: 0.0197253, margin: 0.00493131, sigma: 0.00321479, per_seed: [0.0188526, 0.0170369, 0.0232863]}
      end_drift_m: {measured: 0.288471, margin: 0.260033, sigma: 0.15013, per_seed: [0.138496, 0.438756, 0.288161]}
      rotation_deg: {measured: 0.839164, margin: 0.399714, sigma: 0.230775, per_seed: [1.05661, 0.597044, 0.863839]}
    lower:
      points_fused: {measured: 533087, margin: 53308.7, sigma: 48800.5, per_seed: [556236, 566005, 477020]}
      poses: {measured: 2951, margin: 59.02, sigma: 0, per_seed: [2951, 2951, 2951]}
    exact:
      scans: [300, 300, 300]
      scans_refused: [0, 0, 0]
      points: [8046080, 8046128, 8057373]
      imu_refused: [0, 0, 0]
      saturated_gyro: [0, 0, 0]
      saturated_accel: [0, 0, 0]
  legged_vlp16_xyz_only:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00757108, margin: 0.00189277, sigma: 0.00165267, per_seed: [0.0073449, 0.010215, 0.00666708, 0.00779423, 0.00583419]}
      end_drift_m: {measured: 0.238816, margin: 0.0946254, sigma: 0.0705296, per_seed: [0.236889, 0.251551, 0.121841, 0.306269, 0.277531]}
      rotation_deg: {measured: 0.554062, margin: 0.0715672, sigma: 0.053343, per_seed: [0.49574, 0.497634, 0.592747, 0.577836, 0.606355]}
    lower:
      points_fused: {measured: 613077, margin: 12261.5, sigma: 1268.62, per_seed: [614606, 613917, 613281, 611936, 611645]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [8591918, 8591116, 8591521, 8591387, 8590984]
      imu_refused: [0, 0, 0, 0, 0]
      saturated_gyro: [0, 0, 0, 0, 0]
      saturated_accel: [0, 0, 0, 0, 0]
  legged_vlp16_xyzir:
    seeds: [1, 2, 3, 4, 5]
    upper:
      ate_m: {measured: 0.00791759, margin: 0.0019794, sigma: 0.00302621, per_seed: [0.00505134, 0.00642022, 0.0119822, 0.010259, 0.00587523]}
      end_drift_m: {measured: 0.190759, margin: 0.0812411, sigma: 0.0605536, per_seed: [0.162423, 0.17925, 0.116444, 0.218743, 0.276932]}
      rotation_deg: {measured: 0.553115, margin: 0.0553115, sigma: 0.0358086, per_seed: [0.502269, 0.534146, 0.557739, 0.590055, 0.581364]}
    lower:
      points_fused: {measured: 612741, margin: 12254.8, sigma: 2854.77, per_seed: [608860, 613652, 616561, 611380, 613253]}
      poses: {measured: 5901, margin: 118.02, sigma: 0, per_seed: [5901, 5901, 5901, 5901, 5901]}
    exact:
      scans: [300, 300, 300, 300, 300]
      scans_refused: [0, 0, 0, 0, 0]
      points: [8591918, 8591116, 8591521, 8591387, 8590984]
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
