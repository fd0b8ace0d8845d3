// IkdTree: lazy deletion (box, outside a box, one voxel) with rebuilds of sub-trees that crossed
// the deleted-fraction or balance threshold.
#include "ikd_tree_impl.hpp"

namespace pointwise_lio::core {
namespace {

using ikd::kNone;
using ikd::Overlap;

bool apart(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Box3& box) {
  return (hi.array() < box.min.array()).any() || (lo.array() > box.max.array()).any();
}

bool within(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Box3& box) {
  return (lo.array() >= box.min.array()).all() && (hi.array() <= box.max.array()).all();
}

}  // namespace

// Lazily deletes the live points for which `inside` holds; `classify` tells from a sub-tree's
// live box whether none, some or all of it can be inside. Returns the (possibly rebuilt) root.
template <class Classify, class Inside>
std::int32_t IkdTree::Impl::erase(std::int32_t i, const Classify& classify, const Inside& inside,
                                  std::size_t& count) {
  if (live(i) == 0) return i;
  const Overlap overlap = classify(nodes[i].lo(), nodes[i].hi());
  if (overlap == Overlap::kNone) return i;
  if (overlap == Overlap::kAll) {  // a tagged node keeps its counts: no pullUp from children
    count += live(i);
    tagDeleted(i);
    if (nodes[i].leaf()) return squeezeLeaf(i);
    return needsRebuild(i) ? rebuild(i) : i;
  }
  if (nodes[i].leaf()) {
    Bucket& b = bucketOf(nodes[i]);
    for (std::uint32_t j = 0; j < nodes[i].size; ++j) {
      if (b.deleted(j) || !inside(b.point(j))) continue;
      b.erase(j);
      ++count;
    }
    i = squeezeLeaf(i);
    if (i != kNone) pullUp(i);
    return i;
  }
  const std::int32_t left = erase(nodes[i].left, classify, inside, count);
  nodes[i].left = left;
  const std::int32_t right = erase(nodes[i].right, classify, inside, count);
  nodes[i].right = right;
  pullUp(i);
  if (nodes[i].size == 0) {
    release(i);
    return kNone;
  }
  return needsRebuild(i) ? rebuild(i) : i;
}

void IkdTree::Impl::tagDeleted(std::int32_t i) {
  Node& n = nodes[i];
  if (n.leaf()) {
    Bucket& b = bucketOf(n);
    for (std::uint32_t j = 0; j < n.size; ++j) b.erase(j);
  } else {
    n.subtree_deleted = true;
  }
  n.deleted = n.size;
  n.clearBox();
}

void IkdTree::Impl::pushDown(std::int32_t i) {
  Node& n = nodes[i];
  if (!n.subtree_deleted) return;
  n.subtree_deleted = false;
  if (n.left != kNone) tagDeleted(n.left);
  if (n.right != kNone) tagDeleted(n.right);
}

// Drops the deleted slots of a leaf; releases it when none is left. Returns its index or kNone.
std::int32_t IkdTree::Impl::squeezeLeaf(std::int32_t i) {
  Node& n = nodes[i];
  Bucket& b = bucketOf(n);
  std::uint32_t kept = 0;
  for (std::uint32_t j = 0; j < n.size; ++j)
    if (!b.deleted(j)) b.set(kept++, b.point(j));
  n.size = kept;
  n.deleted = 0;
  if (kept > 0) return i;
  release(i);
  return kNone;
}

std::size_t IkdTree::Impl::eraseBox(const Box3& box, bool outside) {
  std::size_t count = 0;
  if (outside) {
    const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
      if (within(lo, hi, box)) return Overlap::kNone;
      return apart(lo, hi, box) ? Overlap::kAll : Overlap::kSome;
    };
    const auto out = [&](const Eigen::Vector3f& p) { return !box.contains(p); };
    root = erase(root, classify, out, count);
  } else {
    const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
      if (apart(lo, hi, box)) return Overlap::kNone;
      return within(lo, hi, box) ? Overlap::kAll : Overlap::kSome;
    };
    const auto in = [&](const Eigen::Vector3f& p) { return box.contains(p); };
    root = erase(root, classify, in, count);
  }
  compactIfSparse();
  return count;
}

std::size_t IkdTree::Impl::eraseVoxel(const Box3& padded_voxel, const Eigen::Vector3f& key,
                                      float v) {
  const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    return apart(lo, hi, padded_voxel) ? Overlap::kNone : Overlap::kSome;
  };
  const auto same_voxel = [&](const Eigen::Vector3f& q) {
    return Eigen::Vector3f((q / v).array().floor()) == key;
  };
  std::size_t count = 0;
  root = erase(root, classify, same_voxel, count);
  return count;
}

std::size_t IkdTree::deleteBox(const Box3& box) { return impl_->eraseBox(box, false); }

std::size_t IkdTree::deleteOutside(const Box3& box) { return impl_->eraseBox(box, true); }

}  // namespace pointwise_lio::core
