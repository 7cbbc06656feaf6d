#include "kinema/runtime/parents_first_order.h"

#include "kinema/runtime/error.h"

namespace kinema {

std::vector<int> parents_first_order(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.size());
  // 0 = not visited, 1 = on the current parent chain, 2 = placed
  std::vector<char> state(n, 0);
  std::vector<int> order;
  order.reserve(n);
  std::vector<int> chain;
  for (int start = 0; start < n; ++start) {
    chain.clear();
    int b = start;
    // Walk up until a placed bone or a root, then place the chain top-down.
    while (b != -1 && state[b] != 2) {
      if (state[b] == 1)
        throw Error("skeleton", "bone " + std::to_string(b), "parent cycle");
      state[b] = 1;
      chain.push_back(b);
      const int p = skeleton[b].parent;
      if (p < -1 || p >= n)
        throw Error("skeleton", "bone " + std::to_string(b),
                    "parent " + std::to_string(p) + " out of range [-1, " + std::to_string(n) + ")");
      b = p;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      state[*it] = 2;
      order.push_back(*it);
    }
  }
  return order;
}

}  // namespace kinema
