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
      ate_m: {measured: 0.0559087, margin: 0.0104581, sigma: 0.00779504, per_seed: [0.0447525, 0.0524368, 0.062007, 0.0561138, 0.0642336]}
      end_drift_m: {measured: 0.363382, margin: 0.173282, sigma: 0.129157, per_seed: [0.333759, 0.534418, 0.306664, 0.443084, 0.198986]}
      rotation_deg: {measured: 2.94228, margin: 0.294228, sigma: 0.102154, per_seed: [2.93802, 2.7847, 2.96695, 2.95221, 3.0695]}
    lower:
      points_fused: {measured: 725969, margin: 54180.6, sigma: 40383.8, per_seed: [793171, 725504, 721001, 701196, 688973]}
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
      ate_m: {measured: 0.0530457, margin: 0.0132614, sigma: 0.0194373, per_seed: [0.0330329, 0.0800282, 0.0385852, 0.0653203, 0.0482617]}
      end_drift_m: {measured: 1.1146, margin: 0.48118, sigma: 0.35865, per_seed: [0.623409, 0.893617, 1.32252, 1.53113, 1.20232]}
      rotation_deg: {measured: 0.512299, margin: 0.0512299, sigma: 0.0367917, per_seed: [0.507343, 0.454875, 0.512235, 0.535075, 0.551968]}
    lower:
      points_fused: {measured: 881432, margin: 47837.7, sigma: 35656.1, per_seed: [933665, 836614, 864128, 886677, 886075]}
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
      ate_m: {measured: 0.0082028, margin: 0.0020507, sigma: 0.00406953, per_seed: [0.00503576, 0.0106677, 0.0068602, 0.0140338, 0.00441659]}
      end_drift_m: {measured: 0.279626, margin: 0.129719, sigma: 0.0966867, per_seed: [0.205258, 0.279033, 0.181541, 0.426436, 0.305863]}
      rotation_deg: {measured: 0.510119, margin: 0.0510119, sigma: 0.0102975, per_seed: [0.502448, 0.505945, 0.500621, 0.516924, 0.524657]}
    lower:
      points_fused: {measured: 978923, margin: 19578.5, sigma: 3711.28, per_seed: [975018, 984990, 978529, 978850, 977227]}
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
      ate_m: {measured: 0.00783556, margin: 0.00125026, sigma: 0.000931886, per_seed: [0.00771034, 0.00721254, 0.00892121, 0.00862451, 0.00670918]}
      end_drift_m: {measured: 0.148927, margin: 0.0461439, sigma: 0.0343936, per_seed: [0.174447, 0.155727, 0.11585, 0.110965, 0.187644]}
      rotation_deg: {measured: 0.560903, margin: 0.169416, sigma: 0.126275, per_seed: [0.544423, 0.532507, 0.721081, 0.379965, 0.62654]}
    lower:
      points_fused: {measured: 580981, margin: 11619.6, sigma: 8593.36, per_seed: [589822, 581374, 588849, 574542, 570318]}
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
