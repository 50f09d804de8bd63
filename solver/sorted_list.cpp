// Indexed max-heap.
#include "solver/sorted_list.h"

#include <algorithm>
#include <utility>

namespace hrad {

SortedList::SortedList(int size) : key_(size, 0.0), heap_(size), pos_(size) {
  for (int i = 0; i < size; ++i) heap_[i] = pos_[i] = i;
}

void SortedList::Update(int id, double key) {
  const double old = key_[id];
  total_ += key - old;
  key_[id] = key;
  SiftUp(pos_[id]);
  SiftDown(pos_[id]);
}

void SortedList::Resum() {
  total_ = 0;
  for (double k : key_) total_ += k;
}

void SortedList::CollectAtLeast(double floor, std::vector<int>* ids) const {
  ids->clear();
  const int n = static_cast<int>(heap_.size());
  if (n == 0 || !(key_[heap_[0]] >= floor)) return;
  ids->push_back(0);  // heap positions first, breadth first; ids at the end
  for (size_t k = 0; k < ids->size(); ++k)
    for (const int child : {2 * (*ids)[k] + 1, 2 * (*ids)[k] + 2})
      if (child < n && key_[heap_[child]] >= floor) ids->push_back(child);
  for (int& id : *ids) id = heap_[id];
  std::sort(ids->begin(), ids->end());
}

void SortedList::Swap(int i, int j) {
  std::swap(heap_[i], heap_[j]);
  pos_[heap_[i]] = i;
  pos_[heap_[j]] = j;
}

void SortedList::SiftUp(int pos) {
  while (pos > 0) {
    const int parent = (pos - 1) / 2;
    if (!Before(heap_[pos], heap_[parent])) break;
    Swap(pos, parent);
    pos = parent;
  }
}

void SortedList::SiftDown(int pos) {
  const int n = static_cast<int>(heap_.size());
  for (;;) {
    const int l = 2 * pos + 1, r = l + 1;
    int best = pos;
    if (l < n && Before(heap_[l], heap_[best])) best = l;
    if (r < n && Before(heap_[r], heap_[best])) best = r;
    if (best == pos) break;
    Swap(pos, best);
    pos = best;
  }
}

}  // namespace hrad
