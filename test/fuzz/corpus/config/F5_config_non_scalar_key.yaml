lidar:
  [a, b]: 1
