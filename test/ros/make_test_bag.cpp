// Writes the synthetic test recording (synthetic_bag.hpp) as a ROS bag:
//   make_test_bag OUT.bag [--duration S] [--livox] [--gps]
#include <iostream>
#include <string>

#include "synthetic_bag.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_test_bag OUT.bag [--duration S] [--livox] [--gps]\n";
    return 2;
  }
  pointwise_lio::test::BagOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--duration" && i + 1 < argc)
      options.duration_s = std::stod(argv[++i]);
    else if (arg == "--livox")
      options.livox = true;
    else if (arg == "--gps")
      options.gps = true;
    else {
      std::cerr << "make_test_bag: unknown argument " << arg << "\n";
      return 2;
    }
  }
  const int sweeps = pointwise_lio::test::writeSyntheticBag(argv[1], options);
  std::cout << "make_test_bag: wrote " << sweeps
            << (options.livox ? " Livox CustomMsg" : " PointCloud2") << " sweeps"
            << (options.gps ? " with /gps/fix" : "") << " to " << argv[1] << "\n";
  return 0;
}
