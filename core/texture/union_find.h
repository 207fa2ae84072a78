// SPDX-License-Identifier: MIT
// Disjoint sets with path halving and union by size; used for colour pools and surfaces.
#pragma once

#include <numeric>
#include <utility>
#include <vector>

namespace ecvgrasp::internal {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }
  int Size(int x) { return size_[Find(x)]; }
  // Groups in the order of their smallest member; members ascending.
  std::vector<std::vector<int>> Groups() {
    const int n = static_cast<int>(parent_.size());
    std::vector<int> group_of_root(n, -1);
    std::vector<std::vector<int>> groups;
    for (int i = 0; i < n; ++i) {
      const int r = Find(i);
      if (group_of_root[r] < 0) {
        group_of_root[r] = static_cast<int>(groups.size());
        groups.emplace_back();
      }
      groups[group_of_root[r]].push_back(i);
    }
    return groups;
  }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

}  // namespace ecvgrasp::internal
