// The paper's sorted list of surfaces by unshot power: an indexed binary max-heap with
// O(log n) update of any surface's key and O(1) access to the largest.
#pragma once

#include <cstdint>
#include <vector>

namespace hrad {

class SortedList {
 public:
  explicit SortedList(int size = 0);

  int size() const { return static_cast<int>(key_.size()); }
  // Sets the key of `id` and restores heap order.
  void Update(int id, double key);
  double Key(int id) const { return key_[id]; }
  // The id with the largest key (ties: the smaller id, so runs are deterministic).
  int Top() const { return heap_.empty() ? -1 : heap_[0]; }
  double TopKey() const { return heap_.empty() ? 0.0 : key_[heap_[0]]; }
  // The ids whose key is at least `floor`, in increasing id order (O(k log k) for k of them:
  // the heap is walked only where keys reach the floor).
  void CollectAtLeast(double floor, std::vector<int>* ids) const;
  // Sum of all keys, maintained incrementally (re-summed exactly by Resum()).
  double Total() const { return total_; }
  void Resum();

 private:
  bool Before(int a, int b) const {
    return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
  }
  void SiftUp(int pos);
  void SiftDown(int pos);
  void Swap(int i, int j);

  std::vector<double> key_;
  std::vector<int> heap_;  // ids
  std::vector<int> pos_;   // position of each id in heap_
  double total_ = 0;
};

}  // namespace hrad
