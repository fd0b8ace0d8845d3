// Scenes made of exact geometric primitives (planes, oriented boxes, vertical cylinders,
// spheres) with exact ray casting accelerated by a bounding-volume hierarchy.
// World frame: z up, ground at z = 0, metres.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pointwise_lio::sim {

enum class PrimitiveType { kPlane, kBox, kCylinder, kSphere };

/// One solid. Planes are half-spaces {x : normal . x <= offset} (the ground is normal = +z,
/// offset = 0); boxes are oriented (R_world_box); cylinders have a vertical axis.
struct Primitive {
  PrimitiveType type = PrimitiveType::kBox;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< box/sphere centre; cylinder mid-axis
  Eigen::Matrix3d R_world_box = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  ///< box half sizes, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();       ///< plane normal (unit)
  double offset = 0.0;       ///< plane: normal . x = offset on the surface
  double radius = 1.0;       ///< cylinder / sphere radius, m
  double half_height = 1.0;  ///< cylinder half height, m
  float reflectivity = 50.0f;  ///< 0..255, drives the simulated intensity
  /// Foliage (tree crowns, bushes): returns scatter inside it instead of on its surface
  /// (LidarErrorModel::vegetation_scatter_m); a hard surface when that is 0.
  bool vegetation = false;

  static Primitive plane(const Eigen::Vector3d& normal, double offset, float reflectivity);
  /// Box rotated by yaw (about z), then pitch (about y), then roll (about x).
  static Primitive box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                       float reflectivity, double yaw = 0.0, double pitch = 0.0,
                       double roll = 0.0);
  /// Axis-aligned box from its corners.
  static Primitive boxFromCorners(const Eigen::Vector3d& min_corner,
                                  const Eigen::Vector3d& max_corner, float reflectivity);
  static Primitive cylinder(const Eigen::Vector2d& center_xy, double z_min, double z_max,
                            double radius, float reflectivity);
  static Primitive sphere(const Eigen::Vector3d& center, double radius, float reflectivity);

  /// Exact signed distance (negative inside) to the surface.
  double signedDistance(const Eigen::Vector3d& p) const;
  /// Nearest ray parameter in (t_min, t_max) where origin + t * direction enters the surface.
  std::optional<double> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  double t_min, double t_max) const;
  /// Where a ray that entered at t_entry leaves a sphere or box (t_entry for other types).
  double exitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   double t_entry) const;
};

/// Where trajectories may run: a track (rounded rectangle) with clearance from every primitive.
struct TrackRegion {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();       ///< m, world xy
  Eigen::Vector2d half_extent = Eigen::Vector2d(10, 10);  ///< m, half sizes of the track
  double min_flight_z = 1.0;  ///< m, lowest altitude for flying trajectories
  double max_flight_z = 3.0;  ///< m, highest altitude for flying trajectories
};

/// The track every trajectory follows: a rounded rectangle,
///   u(theta) = (cos theta - a cos 3 theta, sin theta + a sin 3 theta) / (1 - a),  a = 0.1,
///   xy = center + scale * half_extent .* u(theta),
/// with |u| <= 1 per axis and a tangent that never vanishes.
constexpr double kTrackSquareness = 0.1;
Eigen::Vector2d trackPoint(const TrackRegion& track, double theta, double scale = 1.0);

struct RayHit {
  double range = 0.0;  ///< m along the unit direction
  int primitive = -1;  ///< index into Scene::primitives()
};

class Scene {
 public:
  Scene(std::string name, std::vector<Primitive> primitives, TrackRegion track);

  /// Nearest hit of the ray origin + t * direction (direction unit) with t in (min, max).
  std::optional<RayHit> castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double min_range, double max_range) const;
  /// Signed distance to the nearest solid (positive in free space).
  double signedDistance(const Eigen::Vector3d& p) const;

  const std::string& name() const { return name_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  const TrackRegion& track() const { return track_; }

 private:
  struct Node {
    Eigen::Vector3d box_min, box_max;
    int left = -1, right = -1;      ///< children (inner node)
    int first = 0, count = 0;       ///< range in order_ (leaf when count > 0)
  };
  int build(int first, int count);
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                const Eigen::Vector3d& inv_direction, double min_range, RayHit& best) const;

  std::string name_;
  std::vector<Primitive> primitives_;
  TrackRegion track_;
  std::vector<int> unbounded_;  ///< planes: tested for every ray
  std::vector<int> order_;      ///< bounded primitives in BVH leaf order
  std::vector<Eigen::Vector3d> prim_min_, prim_max_;  ///< per-primitive bounds
  std::vector<Node> nodes_;
};

/// campus | warehouse | corridor | park. Throws std::invalid_argument for other names.
Scene makeScene(const std::string& name);
std::vector<std::string> sceneNames();

}  // namespace pointwise_lio::sim
