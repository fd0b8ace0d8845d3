// Incremental k-d tree, written for this project from the ikd-Tree paper (Cai, Xu, Zhang 2021):
// configuration check and the public API. The representation and the file layout are described
// in ikd_tree_impl.hpp; the design in docs/KDTREE.md.
#include "pointwise_lio/core/ikd_tree.hpp"

#include <cmath>
#include <sstream>

#include "ikd_tree_impl.hpp"
#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::core {
namespace {

void requireRange(bool ok, const char* name, double value, const char* expected) {
  if (ok) return;
  std::ostringstream msg;
  msg << "parameter '" << name << "' = " << value << " is invalid: expected " << expected;
  throw ConfigError(msg.str());
}

}  // namespace

void IkdTreeConfig::validate() const {
  requireRange(std::isfinite(voxel_size_m) && voxel_size_m >= 0.0, "map/voxel_size", voxel_size_m,
               "a finite value >= 0 m (0 disables thinning)");
  requireRange(balance_alpha > 0.5 && balance_alpha < 1.0, "map/balance_alpha", balance_alpha,
               "a fraction in (0.5, 1)");
  requireRange(delete_alpha > 0.0 && delete_alpha < 1.0, "map/delete_alpha", delete_alpha,
               "a fraction in (0, 1)");
  requireRange(min_rebuild_size >= 4, "map/min_rebuild_size", static_cast<double>(min_rebuild_size),
               "an integer >= 4");
}

IkdTree::IkdTree(IkdTreeConfig config) : impl_(std::make_unique<Impl>(config)) {
  config.validate();
}
IkdTree::~IkdTree() = default;
IkdTree::IkdTree(IkdTree&&) noexcept = default;
IkdTree& IkdTree::operator=(IkdTree&&) noexcept = default;

void IkdTree::build(const std::vector<Eigen::Vector3f>& points) {
  clear();
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite()) pts.push_back(p);
  impl_->nodes.reserve(pts.size() / 3 + 1);
  impl_->buckets.reserve((pts.size() / Impl::kLeafTarget + 1) * 2);
  impl_->root = impl_->buildRange(pts, 0, pts.size());
}

std::size_t IkdTree::insert(const std::vector<Eigen::Vector3f>& points) {
  std::size_t added = 0;
  for (const auto& p : points)
    if (p.allFinite() && impl_->insertThinned(p)) ++added;
  impl_->compactIfSparse();
  return added;
}

std::size_t IkdTree::size() const { return impl_->live(impl_->root); }
std::size_t IkdTree::nodeCount() const { return impl_->sizeOf(impl_->root); }
std::size_t IkdTree::rebuildCount() const { return impl_->rebuilds; }
std::size_t IkdTree::memoryBytes() const {
  const Impl& m = *impl_;
  return sizeof(Impl) + m.nodes.capacity() * sizeof(Impl::Node) +
         m.buckets.capacity() * sizeof(Impl::Bucket) +
         (m.free_nodes.capacity() + m.free_buckets.capacity() + m.path.capacity()) *
             sizeof(std::int32_t) +
         m.scratch.capacity() * sizeof(Eigen::Vector3f);
}

bool IkdTree::checkInvariants() const {
  std::uint32_t size, dead;
  Eigen::Vector3f lo, hi;
  return impl_->consistent(impl_->root, size, dead, lo, hi, false);
}

std::vector<Eigen::Vector3f> IkdTree::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(size());
  impl_->collectLive(impl_->root, out);
  return out;
}

void IkdTree::clear() {
  impl_->nodes = {};
  impl_->buckets = {};
  impl_->free_nodes = {};
  impl_->free_buckets = {};
  impl_->scratch = {};
  impl_->root = ikd::kNone;
}

const IkdTreeConfig& IkdTree::config() const { return impl_->config; }

}  // namespace pointwise_lio::core
